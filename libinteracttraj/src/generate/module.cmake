# Generators: codes + map -> a window Scene. The codes-only baseline and the registry the learned
# decoder plugs into (docs/baseline.md). Torch-free.
itraj_add_module(generate DEPS interacttraj::codes interacttraj::scene)
