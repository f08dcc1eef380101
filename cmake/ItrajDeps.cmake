# Every third-party dependency is found here, once. All are Debian packages installed by
# scripts/install-deps.sh; nothing is downloaded at configure or build time.
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Protobuf REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)          # bookworm 0.7: target `yaml-cpp`
find_package(PkgConfig REQUIRED)

# HDF5 has no CMake config package on Debian: module mode, wrapped once as an INTERFACE target.
# FindHDF5 also lists HDF5's own link dependencies (Debian's libhdf5 needs libcurl, libcrypto and
# libsz for its S3 driver and filters); a shared libhdf5 brings them itself, so only it is linked
# and no target of ours but the llm module links libcurl (ctest layers.configure_without_llm).
find_package(HDF5 REQUIRED COMPONENTS C)
set(_itraj_hdf5_libs ${HDF5_C_LIBRARIES})
list(FILTER _itraj_hdf5_libs INCLUDE REGEX "hdf5[^/]*\\.so")
if(NOT _itraj_hdf5_libs)  # a static libhdf5 needs the whole list
  set(_itraj_hdf5_libs ${HDF5_C_LIBRARIES})
endif()
if(NOT TARGET itraj_hdf5)
  add_library(itraj_hdf5 INTERFACE)
  target_include_directories(itraj_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
  target_link_libraries(itraj_hdf5 INTERFACE ${_itraj_hdf5_libs})
  target_compile_definitions(itraj_hdf5 INTERFACE ${HDF5_C_DEFINITIONS})
  install(TARGETS itraj_hdf5 EXPORT interacttrajTargets)
endif()

# libgd (PNG + animated GIF) has a pkg-config file.
pkg_check_modules(GD REQUIRED IMPORTED_TARGET gdlib)

if(ITRAJ_WITH_TORCH)
  find_package(Torch REQUIRED)
  # at::parallel_for is a header template: in a file compiled without -fopenmp its
  # `#pragma omp parallel` is ignored and the loop runs on one thread. The project's own parallel
  # kernels (model: dropout masks, batched products; train: the fused AdamW) are compiled with it,
  # on the same libgomp as Debian's LibTorch (so at::set_num_threads sets their thread count too).
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()
