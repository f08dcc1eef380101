# The includes of the library against its layer list (scripts/check-layers.sh), and the checker
# itself on a fake tree with planted violations.
add_test(NAME layers.includes COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layers.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layers.checker_catches_violations
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/check_layers_test.sh ${PROJECT_SOURCE_DIR}/scripts/check-layers.sh
                 ${PROJECT_BINARY_DIR}/Testing/tmp/check_layers)
set_tests_properties(layers.includes layers.checker_catches_violations PROPERTIES LABELS unit)
# A configure of the whole tree without the llm module: nothing else may need it or libcurl.
add_test(NAME layers.configure_without_llm
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${PROJECT_BINARY_DIR}/Testing/without-llm
                 -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_LIST_DIR}/without_llm_test.cmake)
set_tests_properties(layers.configure_without_llm PROPERTIES LABELS configure TIMEOUT 300)
# The layout of every C++ file against .clang-format (scripts/check-format.sh), and the checker on
# a scratch tree. Both skip (77) where no clang-format is installed.
add_test(NAME format.check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh ${PROJECT_SOURCE_DIR})
add_test(NAME format.checker_catches_misformatted_files
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/check_format_test.sh ${PROJECT_SOURCE_DIR}/scripts/check-format.sh
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/Testing/tmp/check_format)
set_tests_properties(format.check format.checker_catches_misformatted_files PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
