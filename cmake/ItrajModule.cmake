# The recipes for modules, tests and apps. A dependency that is not there is a configure error
# naming who needs it: an optional part (the LibTorch layers, the llm module) is left out by an
# explicit if() around its lines, never by skipping whatever happens to be missing.

# Stops the configure when one of `deps` names an interacttraj:: target that is not defined.
# kind/name say who needs it ("test 'text'", "app 'interpret'").
function(_itraj_require_deps kind name)
  foreach(d IN LISTS ARGN)
    if(d MATCHES "^interacttraj::(.*)$" AND NOT TARGET ${d})
      message(FATAL_ERROR "${kind} '${name}' needs ${d}, which is not defined: module '${CMAKE_MATCH_1}' is "
                          "missing from the layer list (libinteracttraj/CMakeLists.txt) or switched off "
                          "(ITRAJ_WITH_TORCH / ITRAJ_WITH_LLM); put the ${kind} under the same option")
    endif()
  endforeach()
endfunction()

# itraj_add_module(name [USES module...] [DEPS target...] [PRIVATE_DEPS target...]
#                  [EXTRA_SOURCES file...])
#
# The one recipe for a library module: libinteracttraj/src/<name>/*.cc becomes the static
# library itraj_<name>, aliased interacttraj::<name>, exported as <name>, with the public headers
# in libinteracttraj/include/interacttraj/<name>/.
#   USES          the modules it depends on, by name (core, scene, ...), each defined above it in
#                 the layer list; a module may include the headers of these modules and of no
#                 other (scripts/check-layers.sh, ctest layers.includes)
#   DEPS          third-party targets it links publicly (Threads::Threads, LibTorch)
#   PRIVATE_DEPS  third-party targets its .cc files use
function(itraj_add_module name)
  cmake_parse_arguments(M "" "" "USES;DEPS;PRIVATE_DEPS;EXTRA_SOURCES" ${ARGN})
  set(_uses "")
  foreach(u IN LISTS M_USES)
    if(NOT TARGET interacttraj::${u})
      message(FATAL_ERROR "module '${name}' uses module '${u}', which is not defined above it in the layer list "
                          "(libinteracttraj/CMakeLists.txt) or is switched off (ITRAJ_WITH_TORCH / ITRAJ_WITH_LLM)")
    endif()
    list(APPEND _uses interacttraj::${u})
  endforeach()
  foreach(d IN LISTS M_DEPS M_PRIVATE_DEPS)
    if(d MATCHES "^interacttraj::")
      message(FATAL_ERROR "module '${name}': name the module ${d} in USES (by its short name), not in DEPS")
    endif()
  endforeach()
  list(PREPEND M_DEPS ${_uses})
  file(GLOB _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/libinteracttraj/src/${name}/*.cc)
  if(NOT _srcs)
    message(FATAL_ERROR "module '${name}' has no sources: libinteracttraj/src/${name}/*.cc matches nothing")
  endif()
  add_library(itraj_${name} STATIC ${_srcs} ${M_EXTRA_SOURCES})
  add_library(interacttraj::${name} ALIAS itraj_${name})
  set_target_properties(itraj_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME interacttraj_${name})
  target_compile_features(itraj_${name} PUBLIC cxx_std_17)
  target_compile_options(itraj_${name} PRIVATE -Wall -Wextra)
  target_include_directories(itraj_${name}
    PUBLIC  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/libinteracttraj/include>
            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/libinteracttraj/src)
  target_link_libraries(itraj_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  if(ITRAJ_SANITIZE)
    # A sanitized static library needs the sanitizer runtimes wherever it is linked, including
    # projects that find_package() an installed sanitized build (the install tests).
    target_link_options(itraj_${name} INTERFACE -fsanitize=address,undefined)
  endif()
  install(TARGETS itraj_${name} EXPORT interacttrajTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/libinteracttraj/include/interacttraj/${name}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/interacttraj)
  set_property(GLOBAL APPEND PROPERTY ITRAJ_MODULES itraj_${name})
endfunction()

# itraj_add_test(name [LABELS l...] [DEPS target...] [SOURCES file...])
# tests/<name>/*_test.cc become the gtest binary <name>_test, registered with ctest.
function(itraj_add_test name)
  cmake_parse_arguments(T "" "" "LABELS;DEPS;SOURCES" ${ARGN})
  _itraj_require_deps(test ${name} ${T_DEPS})
  file(GLOB _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${name}/*_test.cc)
  if(NOT _srcs AND NOT T_SOURCES)
    message(FATAL_ERROR "test '${name}' has no sources: tests/${name}/*_test.cc matches nothing")
  endif()
  add_executable(${name}_test ${_srcs} ${T_SOURCES})
  target_link_libraries(${name}_test PRIVATE ${T_DEPS} itraj_test_util GTest::gtest GTest::gtest_main)
  set_target_properties(${name}_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  string(REPLACE ";" "\\;" T_LABELS "${T_LABELS}")  # a list survives PROPERTIES only escaped
  gtest_discover_tests(${name}_test
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${T_LABELS}"
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 120)  # LibTorch test binaries can take seconds to start on a loaded machine
endfunction()
