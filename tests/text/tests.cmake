itraj_add_test(text DEPS interacttraj::text interacttraj::codes nlohmann_json::nlohmann_json)
# The app: exit codes, formats, the openai path's "no base URL" error, or without the llm module
# the error saying so (tests/text/interpret_app_test.cmake).
if(TARGET interpret)
  add_test(NAME text.interpret_app
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:interpret> -DWITH_LLM=${ITRAJ_WITH_LLM} -P ${CMAKE_CURRENT_LIST_DIR}/interpret_app_test.cmake)
  set_tests_properties(text.interpret_app PROPERTIES LABELS unit)
endif()
