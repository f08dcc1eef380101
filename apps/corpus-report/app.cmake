itraj_add_app(corpus-report DEPS interacttraj::dataprep interacttraj::io nlohmann_json::nlohmann_json)
