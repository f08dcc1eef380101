itraj_add_test(mapgen DEPS interacttraj::mapgen interacttraj::io itraj_test_synth)

# The build-map-library app on a shard of built maps (when the apps are built).
if(TARGET itraj_mapgen AND TARGET build-map-library)
  add_executable(mapgen_write_map_shard ${CMAKE_CURRENT_LIST_DIR}/write_map_shard.cc)
  target_link_libraries(mapgen_write_map_shard PRIVATE interacttraj::mapgen interacttraj::io)
  set_target_properties(mapgen_write_map_shard PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_test(NAME mapgen.build_map_library_app
           COMMAND /bin/sh ${CMAKE_CURRENT_LIST_DIR}/build_map_library_app_test.sh
                   $<TARGET_FILE:mapgen_write_map_shard> $<TARGET_FILE:build-map-library>
                   ${PROJECT_BINARY_DIR}/Testing/tmp/build_map_library_app)
  set_tests_properties(mapgen.build_map_library_app PROPERTIES LABELS unit)
endif()
