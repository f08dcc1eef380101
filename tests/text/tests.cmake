itraj_add_test(text DEPS interacttraj::text interacttraj::codes interacttraj::llm nlohmann_json::nlohmann_json)
# The app: exit codes, formats, the openai path's "no base URL" error (tests/text/interpret_app_test.cmake).
if(TARGET interpret)
  add_test(NAME text.interpret_app
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:interpret> -P ${CMAKE_CURRENT_LIST_DIR}/interpret_app_test.cmake)
  set_tests_properties(text.interpret_app PROPERTIES LABELS unit)
endif()
