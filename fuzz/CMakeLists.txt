# libFuzzer targets (-DITRAJ_FUZZ=ON, clang only). scripts/fuzz.sh builds build-fuzz and runs them;
# docs/fuzzing.md records the runs.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ITRAJ_FUZZ=ON needs clang (configure with CC=clang CXX=clang++); "
                      "found ${CMAKE_CXX_COMPILER_ID}")
endif()
if(NOT TARGET itraj_sources)
  message(FATAL_ERROR "ITRAJ_FUZZ=ON: module 'sources' is not built, nothing to fuzz")
endif()

set(ITRAJ_FUZZ_FLAGS -fsanitize=fuzzer,address -fno-omit-frame-pointer -g)

# The library code under test gets libFuzzer's coverage instrumentation and ASan too (without
# libFuzzer's main, which only the fuzz executable links).
foreach(t IN ITEMS itraj_core itraj_geometry itraj_scene itraj_sources)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g)
endforeach()

add_executable(womd_tfrecord_fuzz womd_tfrecord_fuzz.cc)
target_link_libraries(womd_tfrecord_fuzz PRIVATE interacttraj::sources)
target_compile_options(womd_tfrecord_fuzz PRIVATE ${ITRAJ_FUZZ_FLAGS})
target_link_options(womd_tfrecord_fuzz PRIVATE ${ITRAJ_FUZZ_FLAGS})

# Seed-corpus maker: uses the private generated Scenario classes (fuzz-only, never installed).
add_executable(make_womd_seeds make_womd_seeds.cc)
target_link_libraries(make_womd_seeds PRIVATE interacttraj::sources protobuf::libprotobuf)
target_include_directories(make_womd_seeds SYSTEM PRIVATE ${PROJECT_BINARY_DIR}/libinteracttraj/proto_gen)
target_compile_options(make_womd_seeds PRIVATE -fsanitize=address)
target_link_options(make_womd_seeds PRIVATE -fsanitize=address)

# The codes parsers (text and JSON answers of the LLM).
if(TARGET itraj_codes)
  target_compile_options(itraj_codes PRIVATE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g)
  add_executable(codes_parse_fuzz codes_parse_fuzz.cc)
  target_link_libraries(codes_parse_fuzz PRIVATE interacttraj::codes)
  target_compile_options(codes_parse_fuzz PRIVATE ${ITRAJ_FUZZ_FLAGS})
  target_link_options(codes_parse_fuzz PRIVATE ${ITRAJ_FUZZ_FLAGS})
endif()
