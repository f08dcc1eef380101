# THE LAYER LIST: every module, one itraj_add_module() each, in dependency order. USES names the
# modules whose headers a module includes, and nothing else; each is defined above it
# (scripts/check-layers.sh checks both, as ctest layers.includes). docs/architecture.md draws it.
# A module's extra build settings follow the list.

# ---- L0-L2: values -------------------------------------------------------------------------
itraj_add_module(core     DEPS Threads::Threads)
itraj_add_module(geometry USES core)
itraj_add_module(scene    USES core geometry)

# ---- L3: shards on disk, the readers of each source, pictures ---------------------------------
itraj_add_module(io       USES core scene PRIVATE_DEPS itraj_hdf5 nlohmann_json::nlohmann_json)
# WOMD / SUMO / nuPlan -> scene::Scene. Does not write shards (the caller does), so not on `io`.
set(ITRAJ_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/proto_gen)
find_package(EXPAT REQUIRED)
find_package(SQLite3 REQUIRED)
pkg_check_modules(PROJ REQUIRED IMPORTED_TARGET proj)
itraj_add_module(sources  USES core geometry scene
                 PRIVATE_DEPS protobuf::libprotobuf ZLIB::ZLIB EXPAT::EXPAT SQLite::SQLite3 PkgConfig::PROJ
                              nlohmann_json::nlohmann_json
                 EXTRA_SOURCES ${ITRAJ_PROTO_OUT}/womd_scenario.pb.cc)
itraj_add_module(viz      USES core geometry scene PRIVATE_DEPS PkgConfig::GD)

# ---- L4: source -> windows -> shards (preprocess); the codes; the metrics ---------------------
itraj_add_module(dataprep USES core scene io sources PRIVATE_DEPS nlohmann_json::nlohmann_json)
# Psi (map, vehicle and interaction codes), their text/JSON forms and the validator.
itraj_add_module(codes    USES core geometry scene PRIVATE_DEPS nlohmann_json::nlohmann_json)
# Trajectory-realism metrics (ADE/FDE/HD/SCR/MMD, matching, accumulators).
itraj_add_module(metrics  USES core geometry scene)

# ---- L5: language -> codes -> map -> trajectories --------------------------------------------
# Text -> codes: the prompt (from codes::CodeOptions), the offline interpreter, answer checking.
itraj_add_module(text     USES core geometry codes PRIVATE_DEPS nlohmann_json::nlohmann_json)
# The English words the spelling corrector never "corrects" ("fails" is not a typo of "falls"), from
# Debian's word lists (wamerican, wbritish; scripts/install-deps.sh installs them), built in.
set(ITRAJ_WORD_LISTS /usr/share/dict/american-english /usr/share/dict/british-english)
foreach(_list IN LISTS ITRAJ_WORD_LISTS)
  if(NOT EXISTS ${_list})
    message(FATAL_ERROR "interacttraj: ${_list} not found; the interpreter needs Debian's English word "
                        "lists: apt-get install wamerican wbritish (scripts/install-deps.sh installs them)")
  endif()
endforeach()
set(_words_cc ${CMAKE_CURRENT_BINARY_DIR}/generated/english_words.cc)
add_custom_command(OUTPUT ${_words_cc}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DOUT=${_words_cc} "-DWORD_LISTS=${ITRAJ_WORD_LISTS}"
          -P ${PROJECT_SOURCE_DIR}/cmake/make_english_words.cmake
  DEPENDS ${ITRAJ_WORD_LISTS} ${PROJECT_SOURCE_DIR}/cmake/make_english_words.cmake
  COMMENT "English word list for the interpreter's spelling corrector"
  VERBATIM)
target_sources(itraj_text PRIVATE ${_words_cc})
if(ITRAJ_WITH_LLM)
  # The LLM path, ITRAJ_WITH_LLM=ON only: "messages in, text out", an OpenAI-compatible client
  # over libcurl (private), the repair round, a scripted fake, and text -> codes through a model.
  find_package(CURL REQUIRED)
  itraj_add_module(llm    USES core codes text PRIVATE_DEPS CURL::libcurl nlohmann_json::nlohmann_json)
endif()
# Maps from a map code (the procedural builder) and the map library (retrieval by code).
itraj_add_module(mapgen   USES core geometry scene io codes PRIVATE_DEPS nlohmann_json::nlohmann_json)
# Generators (codes + map -> a window Scene): the codes-only baseline and the registry.
itraj_add_module(generate USES core geometry scene codes)
# The evaluation loop behind `evaluate`: Psi(real) -> codes -> generator -> metrics.
itraj_add_module(eval     USES core geometry scene io codes metrics generate
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)
# The text -> codes -> map -> scene chain that apps and C++ users call.
itraj_add_module(pipeline USES core scene codes text mapgen generate)
# The training config (YAML), torch-free so that tools and tests read it without LibTorch.
itraj_add_module(config   USES core codes PRIVATE_DEPS yaml-cpp)

# ---- torch line: the LibTorch layers, ITRAJ_WITH_TORCH=ON only --------------------------------
if(ITRAJ_WITH_TORCH)
  # Window -> tensors (sample.h, torch-free types), padded batches and the multi-shard loader.
  itraj_add_module(tensor    USES core geometry scene io codes DEPS ${TORCH_LIBRARIES})
  # The decoder network, its mixtures, losses and the decoding of outputs into agents.
  itraj_add_module(model     USES core codes tensor PRIVATE_DEPS OpenMP::OpenMP_CXX)
  # The training loop, checkpoints, logs, loss curves; data-parallel on c10d (docs/distributed.md).
  itraj_add_module(train     USES core codes config viz tensor model
                             PRIVATE_DEPS nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
  # The trained decoder behind the generator registry ("decoder") and the shipped model.
  itraj_add_module(inference USES core scene codes generate tensor model train)
endif()

# ---- per-module settings ---------------------------------------------------------------------
# sources: the WOMD Scenario schema, the project's own minimal proto2 subset (field numbers from
# ../shared/docs/data-sources.md); the generated code stays private to `sources`.
set(ITRAJ_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src/sources/proto)
file(MAKE_DIRECTORY ${ITRAJ_PROTO_OUT})
add_custom_command(
  OUTPUT ${ITRAJ_PROTO_OUT}/womd_scenario.pb.cc ${ITRAJ_PROTO_OUT}/womd_scenario.pb.h
  COMMAND protobuf::protoc --cpp_out=${ITRAJ_PROTO_OUT} -I ${ITRAJ_PROTO_DIR} ${ITRAJ_PROTO_DIR}/womd_scenario.proto
  DEPENDS ${ITRAJ_PROTO_DIR}/womd_scenario.proto
  COMMENT "protoc womd_scenario.proto")
target_include_directories(itraj_sources SYSTEM PRIVATE ${ITRAJ_PROTO_OUT})
# protoc's generated code trips -Wextra; keep our warnings for our files only.
set_source_files_properties(${ITRAJ_PROTO_OUT}/womd_scenario.pb.cc PROPERTIES COMPILE_OPTIONS "-w")

# config (a bare config name is also looked up in configs/) and inference (the shipped model).
target_compile_definitions(itraj_config PRIVATE ITRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(ITRAJ_WITH_TORCH)
  target_compile_definitions(itraj_inference PRIVATE ITRAJ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # train's c10d: Debian's libtorch_cpu exports TCPStore and ProcessGroupGloo, but its headers
  # declare them only under USE_DISTRIBUTED and USE_C10D_GLOO, and ProcessGroupGloo.hpp includes
  # Gloo's headers (libgloo-dev). distributed.cc, the only file that includes c10d, gets both.
  find_package(Gloo CONFIG QUIET)
  if(NOT Gloo_FOUND AND NOT EXISTS /usr/include/gloo/config.h)
    message(FATAL_ERROR "interacttraj: the train module needs Gloo's headers for c10d (Debian: apt-get install "
                        "libgloo-dev; scripts/install-deps.sh does it)")
  endif()
  set(_dist_defs USE_DISTRIBUTED USE_C10D_GLOO)
  option(ITRAJ_WITH_NCCL "interacttraj: data-parallel training on CUDA with ProcessGroupNCCL (needs a CUDA LibTorch)" OFF)
  if(ITRAJ_WITH_NCCL)
    if(NOT TORCH_CUDA_LIBRARIES AND NOT TARGET c10_cuda AND NOT TARGET torch_cuda)
      message(FATAL_ERROR "ITRAJ_WITH_NCCL=ON needs a CUDA build of LibTorch (with c10_cuda / torch_cuda); this one "
                          "is CPU only (Debian's libtorch-dev is). Point CMAKE_PREFIX_PATH at a CUDA LibTorch or "
                          "configure with -DITRAJ_WITH_NCCL=OFF.")
    endif()
    list(APPEND _dist_defs USE_C10D_NCCL ITRAJ_WITH_NCCL)
  endif()
  # FusedAdamW's update loop: sqrt without errno, so that it vectorises (train/fused_adamw.h).
  set_source_files_properties(${PROJECT_SOURCE_DIR}/libinteracttraj/src/train/fused_adamw.cc
                              PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
  set_source_files_properties(${PROJECT_SOURCE_DIR}/libinteracttraj/src/train/distributed.cc
                              PROPERTIES COMPILE_DEFINITIONS "${_dist_defs}")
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
