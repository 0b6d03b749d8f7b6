# The C++ example of the jam C library: predict the shipped scene with the shipped weights.
#
#   capi/install.sh /tmp/jam                       # the library, headers and CMake package
#   cmake -S capi/examples -B build -DCMAKE_PREFIX_PATH=/tmp/jam
#   cmake --build build && ./build/predict_scene
#
# -DJAM_STATIC=ON links libjam.a (jam::jam_static) instead of libjam.so (jam::jam).
cmake_minimum_required(VERSION 3.16)
project(jam_predict_scene LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
option(JAM_STATIC "Link the static library libjam.a" OFF)

find_package(jam 0.1 REQUIRED)

add_executable(predict_scene predict_scene.cpp)
if(JAM_STATIC)
  target_link_libraries(predict_scene PRIVATE jam::jam_static)
else()
  target_link_libraries(predict_scene PRIVATE jam::jam)
endif()
# The repository, for the default weights and scene.
target_compile_definitions(predict_scene PRIVATE
  JAM_REPOSITORY="${CMAKE_CURRENT_SOURCE_DIR}/../..")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(predict_scene PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()
