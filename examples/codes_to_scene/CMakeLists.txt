# A separate project that uses an installed interacttraj, the way a user's program would:
#
#   cmake -S examples/codes_to_scene -B /tmp/ex -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build /tmp/ex
#   /tmp/ex/codes_to_scene MODEL_DIR request.txt scene.json
#
# The installed package exports the LibTorch layers too (its config calls find_dependency(Torch)),
# so interacttraj::interacttraj brings the decoder with it.
cmake_minimum_required(VERSION 3.20)
project(itraj_codes_to_scene LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(interacttraj 0.1 REQUIRED)
if(NOT ITRAJ_WITH_TORCH)
  message(FATAL_ERROR "this interacttraj was built without the LibTorch layers (ITRAJ_WITH_TORCH=OFF)")
endif()
add_executable(codes_to_scene main.cc)
target_link_libraries(codes_to_scene PRIVATE interacttraj::interacttraj)
