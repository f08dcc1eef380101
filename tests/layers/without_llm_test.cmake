# ctest layers.configure_without_llm: configures this tree with -DITRAJ_WITH_LLM=OFF
# -DITRAJ_WITH_TORCH=OFF (library, apps, tests and benches) into a scratch dir and reads CMake's
# target graph: text, pipeline and the interpret app are there, the llm module is not, and no
# target links libcurl. Fails when something outside the llm module (or outside an
# if(ITRAJ_WITH_LLM)) comes to need it. Configure only; docs/architecture.md has the full build.
#   cmake -DSOURCE_DIR=... -DWORK_DIR=... -DGENERATOR=... -P without_llm_test.cmake
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR} -G ${GENERATOR}
                        -DCMAKE_BUILD_TYPE=Release -DITRAJ_WITH_LLM=OFF -DITRAJ_WITH_TORCH=OFF
                        -DITRAJ_BUILD_APPS=ON -DITRAJ_BUILD_TESTS=ON -DITRAJ_BUILD_BENCH=ON
                        --graphviz=${WORK_DIR}/targets.dot
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring with -DITRAJ_WITH_LLM=OFF failed (${rc}):\n${out}\n${err}")
endif()
file(READ ${WORK_DIR}/targets.dot dot)
foreach(t itraj_text itraj_pipeline interpret render text_test pipeline_test bench_interpret)
  if(NOT dot MATCHES "label = \"${t}(\"|\\\\n)")
    message(FATAL_ERROR "without the llm module, target '${t}' should still be configured; it is not in ${WORK_DIR}/targets.dot")
  endif()
endforeach()
if(dot MATCHES "label = \"(itraj_llm|llm_test)(\"|\\\\n)")
  message(FATAL_ERROR "-DITRAJ_WITH_LLM=OFF still configures the llm module or its test (${WORK_DIR}/targets.dot)")
endif()
string(TOLOWER "${dot}" dot_lower)
if(dot_lower MATCHES "curl")
  string(REGEX MATCHALL "[^\n]*[Cc][Uu][Rr][Ll][^\n]*" lines "${dot}")
  message(FATAL_ERROR "-DITRAJ_WITH_LLM=OFF: a target still links libcurl:\n${lines}")
endif()
message(STATUS "configured without the llm module: text, pipeline and interpret are there, no target links libcurl")
