# The LLM client: an abstract "messages in, text out" interface, an OpenAI-compatible
# /v1/chat/completions client over libcurl (OpenAI, vLLM, llama.cpp server, Ollama), the one-round
# repair helper and a scripted fake for tests. Optional: nothing else in the library needs a
# network (the default interpreter is offline). libcurl and nlohmann-json stay private.
find_package(CURL REQUIRED)
itraj_add_module(llm DEPS interacttraj::core PRIVATE_DEPS CURL::libcurl nlohmann_json::nlohmann_json)
