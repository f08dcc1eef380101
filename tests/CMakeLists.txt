# One gtest binary per module (tests/<module>/*_test.cc), registered with ctest.
# Labels: unit (pure, fast), data (reads ../shared/fixtures; skips with a message when absent),
# configure (configures the tree again in another setting),
# sumo (runs the SUMO binaries), torch, install.
find_package(GTest REQUIRED)
include(GoogleTest)

find_package(SQLite3 REQUIRED)  # test_util/nuplan_fixture.cc writes synthetic nuPlan files
add_library(itraj_test_util STATIC test_util/scene_builder.cc test_util/paths.cc test_util/nuplan_fixture.cc
                                   test_util/process.cc)
target_include_directories(itraj_test_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(itraj_test_util PRIVATE ITRAJ_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   ITRAJ_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(itraj_test_util PUBLIC interacttraj::scene GTest::gtest PRIVATE SQLite::SQLite3)

itraj_add_test(core     DEPS interacttraj::core)
itraj_add_test(geometry DEPS interacttraj::geometry)
itraj_add_test(scene    DEPS interacttraj::scene)
# Synthetic windows and shards for the learned-model tests (tensor, model, train).
if(TARGET interacttraj::io)
  add_library(itraj_test_synth STATIC test_util/synthetic_windows.cc test_util/shard_damage.cc)
  target_link_libraries(itraj_test_synth PUBLIC itraj_test_util interacttraj::io PRIVATE itraj_hdf5)
endif()
# tests/<m>/tests.cmake, in the layer list's order; the optional layers' tests under their option.
set(_test_dirs io sources dataprep viz codes metrics text mapgen generate eval pipeline config)
if(ITRAJ_WITH_LLM)
  list(APPEND _test_dirs llm)
endif()
if(ITRAJ_WITH_TORCH)
  list(APPEND _test_dirs tensor model train inference)
endif()
foreach(m IN LISTS _test_dirs)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${m}/tests.cmake)
endforeach()
include(${CMAKE_CURRENT_SOURCE_DIR}/layers/tests.cmake)

# find_package(interacttraj) from an installed tree, built by a separate CMake project.
add_test(NAME install.find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_consumer_test.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS install TIMEOUT 600)
# examples/codes_to_scene against the same installed tree: the torch layers through
# find_package, the shipped model, a codes file -> scene.json (read back by the project's reader).
if(ITRAJ_WITH_TORCH)
  add_test(NAME install.example_codes_to_scene
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                   -DSCENE_CHECK=$<TARGET_FILE:itraj_scene_json_check>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_example_test.cmake)
  set_tests_properties(install.example_codes_to_scene PROPERTIES LABELS "install;torch" TIMEOUT 900
                       DEPENDS install.find_package_consumer RESOURCE_LOCK install_prefix)
  set_tests_properties(install.find_package_consumer PROPERTIES RESOURCE_LOCK install_prefix)
endif()
