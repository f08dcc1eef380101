# Benchmarks print their figures; they are never timed tests. docs/performance.md records each
# figure with the command that reproduces it. itraj_add_bench(name DEPS ...): bench/<name>.cc.
function(itraj_add_bench name)
  cmake_parse_arguments(B "" "" "DEPS" ${ARGN})
  _itraj_require_deps(bench ${name} ${B_DEPS})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cc)
  target_link_libraries(${name} PRIVATE ${B_DEPS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

itraj_add_bench(bench_preprocess DEPS interacttraj::dataprep interacttraj::sources interacttraj::io)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench_codes.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench_interpret.cmake)
# The decoder's training step against torch::mm, the PyTorch peer and the loader (LibTorch layers only).
if(ITRAJ_WITH_TORCH)
  itraj_add_bench(bench_train_step DEPS interacttraj::train interacttraj::io)
  # model::batched_matmul against torch::bmm at the step's batched-product shapes.
  itraj_add_bench(bench_batched_matmul DEPS interacttraj::model)
  target_compile_definitions(bench_train_step PRIVATE ITRAJ_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  # Text -> scene with the trained decoder: stage latencies and controllability (docs/results.md).
  itraj_add_bench(bench_generate DEPS interacttraj::inference interacttraj::pipeline)
  target_link_libraries(bench_generate PRIVATE nlohmann_json::nlohmann_json)
endif()
# Data-parallel training (issue 11): 2 ranks x 1 thread against 1 process x 2 threads, running the
# train binary; synthetic shards come from tests/test_util (built with the tests).
if(ITRAJ_WITH_TORCH AND TARGET train AND TARGET itraj_test_synth)
  itraj_add_bench(bench_distributed DEPS interacttraj::train itraj_test_synth)
  add_dependencies(bench_distributed train)
  target_compile_definitions(bench_distributed PRIVATE ITRAJ_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                                                       ITRAJ_TRAIN_BIN="$<TARGET_FILE:train>")
endif()
