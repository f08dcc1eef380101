itraj_add_app(sumo-corpus DEPS interacttraj::dataprep interacttraj::sources interacttraj::io nlohmann_json::nlohmann_json)
