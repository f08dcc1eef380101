# A module, test or app whose interacttraj:: dependency was skipped is skipped too (with a warning),
# so that a partially written tree still configures while modules are being developed.
function(_itraj_missing_deps out)
  set(missing "")
  foreach(d IN LISTS ARGN)
    if(d MATCHES "^interacttraj::" AND NOT TARGET ${d})
      list(APPEND missing ${d})
    endif()
  endforeach()
  set(${out} "${missing}" PARENT_SCOPE)
endfunction()

# itraj_add_module(name [DEPS target...] [PRIVATE_DEPS target...] [EXTRA_SOURCES file...])
#
# The one recipe for a library module: libinteracttraj/src/<name>/*.cc becomes the static
# library itraj_<name>, aliased interacttraj::<name>, exported as <name>, with the public headers
# in libinteracttraj/include/interacttraj/<name>/.
function(itraj_add_module name)
  cmake_parse_arguments(M "" "" "DEPS;PRIVATE_DEPS;EXTRA_SOURCES" ${ARGN})
  _itraj_missing_deps(_missing ${M_DEPS})
  if(_missing)
    message(WARNING "module '${name}' skipped: missing ${_missing}")
    return()
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/libinteracttraj/src/${name}/*.cc)
  if(NOT _srcs)
    message(WARNING "module '${name}' has no sources in libinteracttraj/src/${name}/ yet: skipped")
    return()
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
  _itraj_missing_deps(_missing ${T_DEPS})
  if(_missing)
    message(WARNING "test '${name}' skipped: missing ${_missing}")
    return()
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${name}/*_test.cc)
  if(NOT _srcs AND NOT T_SOURCES)
    message(WARNING "test '${name}' has no tests/${name}/*_test.cc yet: skipped")
    return()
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
