itraj_add_app(generate DEPS interacttraj::inference interacttraj::pipeline)
target_link_libraries(generate PRIVATE nlohmann_json::nlohmann_json)
