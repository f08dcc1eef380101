# Maps from a map code (the procedural builder) and the map library (retrieval by code). Torch-free.
itraj_add_module(mapgen DEPS interacttraj::codes interacttraj::scene interacttraj::io
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)
