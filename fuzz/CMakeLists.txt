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

# The readers of the other files a user hands over (issue 13): shards (io), SUMO net/FCD files and
# GeoPackage geometry blobs (sources), the YAML training config (config), and, in a build with
# torch, the checkpoint loader (train). Each module under test is instrumented like those above.
foreach(t IN ITEMS itraj_io itraj_config)
  if(TARGET ${t})
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g)
  endif()
endforeach()

# itraj_add_fuzz(NAME SOURCE DEPS...): one libFuzzer executable.
function(itraj_add_fuzz name src)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${ITRAJ_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${ITRAJ_FUZZ_FLAGS})
endfunction()

if(TARGET itraj_io)
  itraj_add_fuzz(shard_reader_fuzz shard_reader_fuzz.cc interacttraj::io)
endif()
itraj_add_fuzz(sumo_fuzz sumo_fuzz.cc interacttraj::sources)
target_compile_definitions(sumo_fuzz PRIVATE ITRAJ_FUZZ_SUMO_DATA="${PROJECT_SOURCE_DIR}/tests/data/sumo")
itraj_add_fuzz(gpkg_geometry_fuzz gpkg_geometry_fuzz.cc interacttraj::sources)
if(TARGET itraj_config)
  itraj_add_fuzz(train_config_fuzz train_config_fuzz.cc interacttraj::config)
endif()

# Seed maker for the shard, GeoPackage and config targets: a shard written by ShardWriter, the
# geometry blobs of the synthetic nuPlan map of the tests (tests/test_util/nuplan_fixture.cc) and
# config::to_yaml of the default config.
if(TARGET itraj_io AND TARGET itraj_config)
  find_package(SQLite3 REQUIRED)
  add_executable(make_fuzz_seeds make_fuzz_seeds.cc ${PROJECT_SOURCE_DIR}/tests/test_util/nuplan_fixture.cc
                               ${PROJECT_SOURCE_DIR}/tests/test_util/scene_builder.cc)
  target_include_directories(make_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(make_fuzz_seeds PRIVATE interacttraj::io interacttraj::config SQLite::SQLite3)
  target_compile_options(make_fuzz_seeds PRIVATE -fsanitize=address)
  target_link_options(make_fuzz_seeds PRIVATE -fsanitize=address)
endif()

# The checkpoint loader (needs LibTorch: configure with -DITRAJ_WITH_TORCH=ON; scripts/fuzz.sh
# checkpoint uses its own build directory for that).
if(TARGET itraj_train)
  foreach(t IN ITEMS itraj_tensor itraj_model itraj_train)
    target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g)
  endforeach()
  itraj_add_fuzz(checkpoint_fuzz checkpoint_fuzz.cc interacttraj::train)
  target_compile_definitions(checkpoint_fuzz PRIVATE ITRAJ_FUZZ_MODEL_DIR="${PROJECT_SOURCE_DIR}/data/models/default")
endif()
