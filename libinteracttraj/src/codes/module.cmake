# The codes (map, vehicle, interaction), Psi, their text/JSON formats and the validator. Torch-free.
itraj_add_module(codes DEPS interacttraj::scene PRIVATE_DEPS nlohmann_json::nlohmann_json)
