itraj_add_app(render DEPS interacttraj::viz interacttraj::io interacttraj::pipeline)
# With the LibTorch layers, `render --codes` draws the shipped model's scene (--generator decoder).
if(ITRAJ_WITH_TORCH)
  target_link_libraries(render PRIVATE interacttraj::inference)
  target_compile_definitions(render PRIVATE ITRAJ_HAVE_DECODER=1)
endif()
