# Installs the build tree into a scratch prefix, builds examples/codes_to_scene against it with
# find_package(interacttraj) (the LibTorch layers included), runs it with the shipped model on a
# codes file, and checks the scene.json it wrote with the project's own reader (SCENE_CHECK).
include(${CMAKE_CURRENT_LIST_DIR}/install_and_build.cmake)
set(ebuild ${BINARY_DIR}/Testing/install-example)
itraj_install_and_build(${BINARY_DIR}/Testing/install-prefix-example ${ebuild} ${SOURCE_DIR}/examples/codes_to_scene
                        "examples/codes_to_scene")
set(out_json ${ebuild}/scene.json)
execute_process(COMMAND ${ebuild}/codes_to_scene ${SOURCE_DIR}/data/models/default
                        ${SOURCE_DIR}/examples/codes_to_scene/request.txt ${out_json}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "codes_to_scene said: ${out}${err}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "generator decoder")
  message(FATAL_ERROR "codes_to_scene failed (rc=${rc}): ${out}${err}")
endif()
# The request has three vehicle rows: the scene must have three agents.
execute_process(COMMAND ${SCENE_CHECK} ${out_json} 3 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the example's scene.json did not pass the reader's check (rc=${rc}): ${out}${err}")
endif()
message(STATUS "scene check: ${out}")
