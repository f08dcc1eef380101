# The decoder network (torch::nn modules), its mixtures, losses and the decoding of its outputs
# into ego-frame agents (docs/model.md).
itraj_add_module(model DEPS interacttraj::tensor)
