# The training loop, checkpoints, logs and loss-curve pictures behind `train` (docs/model.md), and
# data-parallel training on c10d (docs/distributed.md).
itraj_add_module(train DEPS interacttraj::model interacttraj::config interacttraj::viz
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)

if(TARGET itraj_train)
  # c10d: Debian's libtorch_cpu exports TCPStore and ProcessGroupGloo, but its headers declare them
  # only under USE_DISTRIBUTED and USE_C10D_GLOO, and ProcessGroupGloo.hpp includes Gloo's headers
  # (libgloo-dev). Debian's exported torch target already carries both definitions (with USE_RPC
  # and USE_TENSORPIPE); distributed.cc, the only file that includes c10d, sets them itself so as
  # not to depend on that.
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
  set_source_files_properties(${PROJECT_SOURCE_DIR}/libinteracttraj/src/train/distributed.cc
                              PROPERTIES COMPILE_DEFINITIONS "${_dist_defs}")
endif()
