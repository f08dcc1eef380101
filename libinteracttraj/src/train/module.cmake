# The training loop, checkpoints, logs and loss-curve pictures behind `train` (docs/model.md).
itraj_add_module(train DEPS interacttraj::model interacttraj::config interacttraj::viz
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)
