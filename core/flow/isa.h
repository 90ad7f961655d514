// Which instruction set the flow's row kernels (packed_linear.h) run on in this process.
//
// The default build targets any x86-64 with AVX2 + FMA; the row kernels are also compiled
// a second time with AVX-512F (packed_linear_avx512.cpp), and the process picks one at run
// time: AVX-512 where that variant was built (the compiler took -mavx512f) and the CPU and
// OS support AVX-512F, else AVX2. FLOWSTYLE_ISA=avx2 forces the AVX2 kernels (tests and
// benchmarks compare the two); FLOWSTYLE_ISA=avx512 asks for AVX-512 and falls back to AVX2
// with a warning on stderr where it cannot run. Decided once, on the first call.
//
// Only the row kernels dispatch: Eigen's own products keep the compile-time target.
#pragma once

namespace fs::flow {

enum class Isa { Avx2, Avx512 };

// The process's choice (the first call reads FLOWSTYLE_ISA and the CPU).
Isa kernel_isa();
// "avx2" or "avx512".
const char* isa_name(Isa isa);
// The AVX-512 variant can run here: it was compiled in and the CPU has AVX-512F.
bool avx512_available();
// The rule kernel_isa() applies: env is FLOWSTYLE_ISA's value (null when unset). *note, when
// given, is set to a warning for a value that cannot be honoured, else to null.
Isa choose_isa(const char* env, bool avx512_ok, const char** note = nullptr);

}  // namespace fs::flow
