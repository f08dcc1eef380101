# The trained decoder behind the generator interface ("decoder"), loading checkpoints and the
# shipped default model (docs/model.md, "Generating").
itraj_add_module(inference DEPS interacttraj::train interacttraj::generate)
if(TARGET itraj_inference)
  target_compile_definitions(itraj_inference PRIVATE ITRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
