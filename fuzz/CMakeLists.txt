# libFuzzer targets for the BVH reader and the model-file reader: a separate small project,
# not part of the default build (it needs clang with -fsanitize=fuzzer). scripts/fuzz
# configures, builds and runs one for a bounded time or count:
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

# The model-file reader: decode, configuration, and (for small configurations) building
# the model, so the whole flow room is compiled in.
file(GLOB FLOW_SOURCES ${ROOT}/core/flow/*.cpp)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
add_executable(model_file_fuzz
  model_file_fuzz.cpp
  ${FLOW_SOURCES}
  ${ROOT}/core/common/atomic_file.cpp
  ${ROOT}/core/common/standardization.cpp
  ${ROOT}/core/common/thread_pool.cpp)
target_include_directories(model_file_fuzz PRIVATE ${ROOT})
target_link_libraries(model_file_fuzz PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(model_file_fuzz PRIVATE -g -O1 -mavx2 -mfma -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
target_link_options(model_file_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
