# Thin apps: flag parsing + one library call each. Binaries land in build/bin/.
find_package(CLI11 REQUIRED)
add_library(itraj_app_common INTERFACE)
target_include_directories(itraj_app_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(itraj_app_common INTERFACE CLI11::CLI11 interacttraj::core)

# itraj_add_app(name DEPS ...): apps/<name>/main.cc -> build/bin/<name>
function(itraj_add_app name)
  cmake_parse_arguments(A "" "" "DEPS" ${ARGN})
  _itraj_require_deps(app ${name} ${A_DEPS})
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}/main.cc)
  target_link_libraries(${name} PRIVATE itraj_app_common ${A_DEPS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# apps/<name>/app.cmake; the LibTorch apps under ITRAJ_WITH_TORCH.
set(_apps preprocess render codes evaluate interpret build-map-library corpus-report sumo-corpus label-agreement)
if(ITRAJ_WITH_TORCH)
  list(APPEND _apps train generate)
endif()
foreach(app IN LISTS _apps)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${app}/app.cmake)
endforeach()
