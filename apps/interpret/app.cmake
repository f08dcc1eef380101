itraj_add_app(interpret DEPS interacttraj::text interacttraj::codes)
# With the llm module, --llm openai and --show-prompt too (the offline interpreter needs neither).
if(ITRAJ_WITH_LLM)
  target_link_libraries(interpret PRIVATE interacttraj::llm)
  target_compile_definitions(interpret PRIVATE ITRAJ_HAVE_LLM=1)
endif()
