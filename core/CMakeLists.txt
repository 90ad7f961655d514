# flowstyle_core: everything but the front ends, one static library per room so the
# dependency direction is enforced by the linker:
#   common <- motion <- rig <- features <- train
#   common <- flow <- train;  style <- flow, features, train (style_adaptation fine-tunes)
#   common <- analysis <- style (the style metric clusters);  eval <- style, analysis
# No GL, GLFW or ImGui anywhere in here.
function(flowstyle_module name)
  file(GLOB SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(SOURCES)
    add_library(fs_${name} STATIC ${SOURCES})
    target_include_directories(fs_${name} PUBLIC ${CMAKE_SOURCE_DIR})
    target_link_libraries(fs_${name} PUBLIC ${ARGN})
  else()   # header-only so far
    add_library(fs_${name} INTERFACE)
    target_include_directories(fs_${name} INTERFACE ${CMAKE_SOURCE_DIR})
    target_link_libraries(fs_${name} INTERFACE ${ARGN})
  endif()
endfunction()

flowstyle_module(common Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
flowstyle_module(motion fs_common)
flowstyle_module(rig fs_motion)
flowstyle_module(features fs_rig)
flowstyle_module(flow fs_common)
flowstyle_module(train fs_flow fs_features)

flowstyle_module(style fs_flow fs_features fs_train fs_analysis)
# analysis: generic numerics over arrays of codes (PCA, t-SNE, cluster scores, classifiers).
flowstyle_module(analysis fs_common)
# eval: quality figures of transfers against real clips and baselines.
flowstyle_module(eval fs_style fs_analysis fs_train)

add_library(flowstyle_core INTERFACE)
target_link_libraries(flowstyle_core INTERFACE fs_eval fs_analysis fs_style fs_train fs_features fs_rig fs_motion fs_flow fs_common)

# The gradient sum of data-parallel training must round the same on one process and on N
# ranks (core/train/data_parallel.h): no fused multiply-add contraction there.
set_source_files_properties(train/data_parallel.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Adam's update takes a square root per element; without errno to set (v >= 0 always) GCC
# vectorises the loop, with the same operations per element.
set_source_files_properties(train/adam.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# The flow's row kernel, attention16, GELU and LayerNorm are compiled a second time for AVX-512 and
# picked at run time (core/flow/isa.h). Only these files get the flags: they include no Eigen and no std::
# templates, so no inline code compiled with AVX-512 is shared with another object.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx512f -mfma" FLOWSTYLE_CXX_HAS_AVX512F)
if(FLOWSTYLE_CXX_HAS_AVX512F)
  set_source_files_properties(flow/packed_linear_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mfma")
  # (its transpose's shuffles: GCC 12's false positive, as for the blocked GEMM below)
  set_source_files_properties(flow/attention16_avx512.cpp flow/gelu_avx512.cpp flow/layernorm_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mfma;-Wno-uninitialized;-Wno-maybe-uninitialized")
endif()
# The bf16 matrix-vector kernel (core/flow/bf16_kernels.h), under the same rule: only this
# file gets -mavx512bf16, and the process calls it only where the CPU has AVX512_BF16.
check_cxx_compiler_flag("-mavx512f -mavx512bf16 -mfma" FLOWSTYLE_CXX_HAS_AVX512BF16)
if(FLOWSTYLE_CXX_HAS_AVX512BF16)
  set_source_files_properties(flow/bf16_gemv_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512bf16;-mfma")
endif()
# The blocked GEMM (core/flow/gemm_kernels.h), under the same rule: its fp32 file gets
# -mavx512f, its bf16 file -mavx512bf16. GCC 12 reports its own _mm512_undefined_* inside the
# shuffle intrinsics as uninitialized (a false positive of its headers), so those two
# warnings are off in these two files only.
if(FLOWSTYLE_CXX_HAS_AVX512F)
  set_source_files_properties(flow/gemm_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mfma;-Wno-uninitialized;-Wno-maybe-uninitialized")
endif()
if(FLOWSTYLE_CXX_HAS_AVX512BF16)
  set_source_files_properties(flow/gemm_bf16_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512bf16;-mfma;-Wno-uninitialized;-Wno-maybe-uninitialized")
endif()
