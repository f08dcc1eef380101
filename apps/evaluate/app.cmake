itraj_add_app(evaluate DEPS interacttraj::eval)
# With the LibTorch layers, the trained decoder is a generator too (--generator decoder).
if(ITRAJ_WITH_TORCH)
  target_link_libraries(evaluate PRIVATE interacttraj::inference)
  target_compile_definitions(evaluate PRIVATE ITRAJ_HAVE_DECODER=1)
endif()
