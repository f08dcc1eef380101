# Psi per window of one interacttraj source tree (ITRAJ_SOURCE), for bench/bench_psi_before_after.sh:
# the same driver built against the current tree and against an older commit's, so that the two
# are timed in one run. Only the torch-free layers it needs are built.
cmake_minimum_required(VERSION 3.20)
project(psi_before_after LANGUAGES C CXX)
set(ITRAJ_SOURCE "" CACHE PATH "an interacttraj source tree")
if(NOT ITRAJ_SOURCE)
  message(FATAL_ERROR "psi_before_after: set -DITRAJ_SOURCE=<an interacttraj source tree>")
endif()
set(ITRAJ_WITH_TORCH OFF CACHE BOOL "" FORCE)
set(ITRAJ_WITH_SUMO OFF CACHE BOOL "" FORCE)
set(ITRAJ_WITH_LLM OFF CACHE BOOL "" FORCE)
add_subdirectory(${ITRAJ_SOURCE} itraj EXCLUDE_FROM_ALL)
add_executable(psi_driver ${CMAKE_CURRENT_SOURCE_DIR}/psi_driver.cc)
target_link_libraries(psi_driver PRIVATE interacttraj::codes interacttraj::io)
set_target_properties(psi_driver PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
