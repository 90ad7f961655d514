// Which instruction set the flow's row kernels (packed_linear.h), attention16 and GELU
// (attention16_kernels.h, gelu_kernels.h) run on in this process,
// and whether the bf16 matrix-vector kernel (bf16_kernels.h) may run.
//
// The default build targets any x86-64 with AVX2 + FMA; the row kernels are also compiled
// a second time with AVX-512F (packed_linear_avx512.cpp, attention16_avx512.cpp,
// gelu_avx512.cpp), and the process picks one at run
// time: AVX-512 where that variant was built (the compiler took -mavx512f) and the CPU and
// OS support AVX-512F, else AVX2. FLOWSTYLE_ISA=avx2 forces the AVX2 kernels (tests and
// benchmarks compare the two); FLOWSTYLE_ISA=avx512 asks for AVX-512 and falls back to AVX2
// with a warning on stderr where it cannot run. Decided once, on the first call.
//
// bf16 (bf16_gemv_avx512.cpp, built with -mavx512bf16) is not a default: synthesis uses it
// only when asked (SynthesisOptions, --precision bf16), and only where it was built and the
// CPU has AVX512_BF16, AVX512BW and AVX-512F. FLOWSTYLE_ISA=avx2 or =avx512 rule it out too, which is
// how a CPU without it is imitated; FLOWSTYLE_ISA=avx512bf16 (or auto, or unset) allows it.
//
// The blocked GEMM (gemm.h: gemm_avx512.cpp, gemm_bf16_avx512.cpp) follows the same two
// rules: its fp32 kernel runs where kernel_isa() is AVX-512, its bf16 kernel only where
// bf16_available(). Eigen's own products keep the compile-time target.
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

// The bf16 kernel can run on this CPU and build (FLOWSTYLE_ISA aside).
bool bf16_supported();
// The rule for FLOWSTYLE_ISA: bf16 is allowed where bf16_ok and env is unset, empty, "auto",
// "avx512bf16" or a value choose_isa() does not know; "avx2" and "avx512" rule it out.
bool choose_bf16(const char* env, bool bf16_ok);
// The process's answer (decided once): choose_bf16(FLOWSTYLE_ISA, bf16_supported()).
bool bf16_available();
// Why bf16 cannot run here (a sentence for an error message), or null where it can.
const char* bf16_unavailable_reason();

}  // namespace fs::flow
