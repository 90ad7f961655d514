# libFuzzer target for the BVH reader: a separate small project, not part of the default
# build (it needs clang with -fsanitize=fuzzer). scripts/fuzz-bvh configures, builds and
# runs it for a bounded time:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
cmake_minimum_required(VERSION 3.20)
project(flowstyle_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The fuzz targets need clang (Debian packages: clang libclang-rt-14-dev); "
                      "configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

get_filename_component(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
add_executable(bvh_fuzz
  bvh_fuzz.cpp
  ${ROOT}/core/motion/bvh_reader.cpp
  ${ROOT}/core/motion/bvh_writer.cpp
  ${ROOT}/core/motion/skeleton.cpp
  ${ROOT}/core/motion/forward_kinematics.cpp
  ${ROOT}/core/common/atomic_file.cpp)
target_include_directories(bvh_fuzz PRIVATE ${ROOT})
target_link_libraries(bvh_fuzz PRIVATE Eigen3::Eigen)
target_compile_options(bvh_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                       -fno-omit-frame-pointer)
target_link_options(bvh_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
