// The AVX-512 kernel tests' one precondition: the kernel's file was compiled with AVX-512
// (the compiler took -mavx512f) and this CPU runs it. Otherwise a test warns and does
// nothing: the AVX2 paths it would compare against are tested on their own.
#pragma once

#include "core/flow/isa.h"

#include <catch2/catch.hpp>

inline bool avx512_kernel_runs(bool built, const char* kernel) {
    if (built && fs::flow::avx512_available()) return true;
    WARN("AVX-512 " << kernel << " not built or not supported here: skipped");
    return false;
}
