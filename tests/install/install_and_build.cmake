# Included by the install tests (cmake -P scripts): installs the build tree BINARY_DIR into a
# scratch prefix, then configures and builds a separate CMake project against it with
# find_package(interacttraj). Any failure ends the script, naming the step.
#   itraj_install_and_build(PREFIX BUILD_DIR PROJECT_DIR WHAT)
function(itraj_install_and_build prefix build project what)
  file(REMOVE_RECURSE ${prefix} ${build})
  execute_process(COMMAND ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix}
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake --install failed: ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${project} -B ${build}
                          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring ${what} against ${prefix} failed: ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${build} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building ${what} failed: ${rc}")
  endif()
endfunction()
