# The client is tested against an in-process HTTP server on 127.0.0.1 (cpp-httplib, tests only);
# the LLM path also through the pipeline.
itraj_add_test(llm DEPS interacttraj::llm interacttraj::pipeline)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(llm_test PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
