# THE LAYER LIST: one itraj_add_module() per module, in dependency order. A module may depend only
# on modules above it. Everything above the "torch" line builds without LibTorch
# (docs/architecture.md draws the graph).

# ---- L0-L2: values -------------------------------------------------------------------------
itraj_add_module(core     DEPS Threads::Threads)
itraj_add_module(geometry DEPS interacttraj::core)
itraj_add_module(scene    DEPS interacttraj::geometry)

# ---- L3: on-disk formats and the readers of each source ------------------------------------
itraj_add_module(io       DEPS interacttraj::scene PRIVATE_DEPS itraj_hdf5 nlohmann_json::nlohmann_json)

# The WOMD Scenario schema: the project's own minimal proto2 subset (field numbers from
# ../shared/docs/data-sources.md); generated code stays private to `sources`.
set(ITRAJ_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src/sources/proto)
set(ITRAJ_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/proto_gen)
file(MAKE_DIRECTORY ${ITRAJ_PROTO_OUT})
add_custom_command(
  OUTPUT ${ITRAJ_PROTO_OUT}/womd_scenario.pb.cc ${ITRAJ_PROTO_OUT}/womd_scenario.pb.h
  COMMAND protobuf::protoc --cpp_out=${ITRAJ_PROTO_OUT} -I ${ITRAJ_PROTO_DIR} ${ITRAJ_PROTO_DIR}/womd_scenario.proto
  DEPENDS ${ITRAJ_PROTO_DIR}/womd_scenario.proto
  COMMENT "protoc womd_scenario.proto")
find_package(EXPAT REQUIRED)
find_package(SQLite3 REQUIRED)
pkg_check_modules(PROJ REQUIRED IMPORTED_TARGET proj)
# The readers only produce scene::Scene values; writing shards is the caller's business, so
# `sources` does not depend on `io` (it sits beside it in L3).
itraj_add_module(sources  DEPS interacttraj::scene
                 PRIVATE_DEPS protobuf::libprotobuf ZLIB::ZLIB EXPAT::EXPAT SQLite::SQLite3 PkgConfig::PROJ
                              nlohmann_json::nlohmann_json
                 EXTRA_SOURCES ${ITRAJ_PROTO_OUT}/womd_scenario.pb.cc)
if(TARGET itraj_sources)
  target_include_directories(itraj_sources SYSTEM PRIVATE ${ITRAJ_PROTO_OUT})
  # protoc's generated code trips -Wextra; keep our warnings for our files only.
  set_source_files_properties(${ITRAJ_PROTO_OUT}/womd_scenario.pb.cc PROPERTIES COMPILE_OPTIONS "-w")
endif()

# ---- L3: pictures --------------------------------------------------------------------------
itraj_add_module(viz      DEPS interacttraj::scene PRIVATE_DEPS PkgConfig::GD)

# ---- L4: source -> windows -> shards (the engine of `preprocess`) ---------------------------
itraj_add_module(dataprep DEPS interacttraj::sources interacttraj::io
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)

# ---- later layers are added by their issues (codes, metrics, text, mapgen, generate, ...) ----
foreach(m IN ITEMS codes metrics llm text mapgen generate eval pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${m}/module.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/src/${m}/module.cmake)
  endif()
endforeach()

# ---- the training config (YAML; torch-free, so tools and tests read it without LibTorch) -------
# A bare config name is also looked up in the source tree's configs/ (compiled in).
itraj_add_module(config DEPS interacttraj::codes PRIVATE_DEPS yaml-cpp)
if(TARGET itraj_config)
  target_compile_definitions(itraj_config PRIVATE ITRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# ---- torch line ----------------------------------------------------------------------------
# Below: LibTorch layers. tensor (window -> tensors, loader) -> model (the decoder, losses) ->
# train (the training loop, checkpoints) -> inference (the decoder as a generator).
if(ITRAJ_WITH_TORCH)
  include(${CMAKE_CURRENT_SOURCE_DIR}/src/tensor/module.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/src/model/module.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/src/train/module.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/src/inference/module.cmake)
endif()

# ---- the umbrella target and the install/export ---------------------------------------------
get_property(_mods GLOBAL PROPERTY ITRAJ_MODULES)
add_library(interacttraj INTERFACE)
add_library(interacttraj::interacttraj ALIAS interacttraj)
target_link_libraries(interacttraj INTERFACE ${_mods})
install(TARGETS interacttraj EXPORT interacttrajTargets)
install(EXPORT interacttrajTargets NAMESPACE interacttraj::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/interacttraj)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/interacttrajConfig.cmake.in
  ${PROJECT_BINARY_DIR}/interacttrajConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/interacttraj)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/interacttrajConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/interacttrajConfig.cmake
              ${PROJECT_BINARY_DIR}/interacttrajConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/interacttraj)
