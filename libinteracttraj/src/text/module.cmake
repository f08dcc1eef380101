# Text -> codes: the interaction-aware prompt (generated from codes::CodeOptions), the offline
# rule-based interpreter (the default; no network) and the LLM path through llm::LlmClient.
#
# The layer list includes `text` before `llm`, but text depends on llm. When llm is not defined
# yet, the module is defined at the end of this directory instead (and added to the umbrella
# target by hand, since the umbrella's module list has been read by then).
if(TARGET interacttraj::llm OR NOT EXISTS ${CMAKE_CURRENT_LIST_DIR}/../llm/module.cmake)
  itraj_add_module(text DEPS interacttraj::codes interacttraj::llm)
else()
  function(_itraj_add_text_module)
    itraj_add_module(text DEPS interacttraj::codes interacttraj::llm)
    if(TARGET itraj_text AND TARGET interacttraj)
      target_link_libraries(interacttraj INTERFACE itraj_text)
    endif()
  endfunction()
  cmake_language(DEFER CALL _itraj_add_text_module)
endif()
