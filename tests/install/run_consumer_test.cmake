# Installs the build tree into a scratch prefix, then builds and runs tests/install/consumer, a
# separate CMake project that does find_package(interacttraj) and links interacttraj::interacttraj.
include(${CMAKE_CURRENT_LIST_DIR}/install_and_build.cmake)
set(cbuild ${BINARY_DIR}/Testing/install-consumer)
itraj_install_and_build(${BINARY_DIR}/Testing/install-prefix ${cbuild} ${SOURCE_DIR}/tests/install/consumer
                        "the consumer")
execute_process(COMMAND ${cbuild}/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "consumer said: ${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "window agents=2 ego=\\(0,0\\)")
  message(FATAL_ERROR "consumer failed (rc=${rc}): ${out}")
endif()
