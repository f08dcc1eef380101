itraj_add_test(text DEPS interacttraj::text interacttraj::codes interacttraj::llm nlohmann_json::nlohmann_json)
