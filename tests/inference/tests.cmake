itraj_add_test(inference LABELS torch DEPS interacttraj::inference interacttraj::pipeline)

# generate end to end with the shipped model: files per sample, scene.json read back,
# to_scenarionet.py's pickle, and the FCD export read by SUMO's own traceExporter.py and
# plot_trajectories.py.
if(TARGET generate)
  add_test(NAME inference.generate_app_exports
           COMMAND /bin/sh ${CMAKE_CURRENT_LIST_DIR}/generate_app_test.sh $<TARGET_FILE:generate>
                   $<TARGET_FILE:itraj_scene_json_check> ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/Testing/tmp/generate_app)
  set_tests_properties(inference.generate_app_exports PROPERTIES LABELS "torch;sumo" SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
