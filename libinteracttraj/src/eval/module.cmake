# The evaluation loop behind `evaluate`: Psi(real) -> codes -> generator -> metrics, breakdowns and
# code consistency (docs/evaluation.md). Torch-free.
itraj_add_module(eval DEPS interacttraj::generate interacttraj::metrics interacttraj::codes interacttraj::io
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)
