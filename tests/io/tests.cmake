# The HDF5 C API is linked too: the error tests forge bad attributes in otherwise valid shards;
# zlib unpacks the fuzz inputs of tests/data/io.
itraj_add_test(io DEPS interacttraj::io itraj_hdf5 itraj_test_synth nlohmann_json::nlohmann_json ZLIB::ZLIB)

# scripts/read_shard_example.py (h5py only) against a shard written by the C++ writer.
add_executable(io_write_example_shard ${CMAKE_CURRENT_LIST_DIR}/write_example_shard.cc)
target_link_libraries(io_write_example_shard PRIVATE interacttraj::io itraj_test_util)
set_target_properties(io_write_example_shard PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
add_test(NAME io.read_shard_example
         COMMAND /bin/sh ${CMAKE_CURRENT_LIST_DIR}/read_shard_example_test.sh
                 $<TARGET_FILE:io_write_example_shard> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/Testing/tmp/read_shard_example)
set_tests_properties(io.read_shard_example PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# Reads and validates an exported scene.json (the install test of examples/codes_to_scene).
add_executable(itraj_scene_json_check ${CMAKE_CURRENT_LIST_DIR}/scene_json_check.cc)
target_link_libraries(itraj_scene_json_check PRIVATE interacttraj::io)
set_target_properties(itraj_scene_json_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
