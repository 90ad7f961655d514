#include "core/flow/isa.h"

#include "core/flow/bf16_kernels.h"
#include "core/flow/packed_linear_kernels.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace fs::flow {

const char* isa_name(Isa isa) { return isa == Isa::Avx512 ? "avx512" : "avx2"; }

bool avx512_available() {
#if defined(__x86_64__) || defined(__i386__)
    // libgcc's check includes the OS's XCR0 bits for the zmm and mask state.
    __builtin_cpu_init();
    return detail::avx512_kernels_built() && __builtin_cpu_supports("avx512f");
#else
    return false;
#endif
}

Isa choose_isa(const char* env, bool avx512_ok, const char** note) {
    if (note) *note = nullptr;
    const Isa best = avx512_ok ? Isa::Avx512 : Isa::Avx2;
    if (!env || !*env || std::strcmp(env, "auto") == 0) return best;
    if (std::strcmp(env, "avx2") == 0) return Isa::Avx2;
    if (std::strcmp(env, "avx512") == 0 || std::strcmp(env, "avx512bf16") == 0) {
        if (!avx512_ok && note) *note = "FLOWSTYLE_ISA=avx512: this CPU or build has no AVX-512 kernels; using avx2";
        return best;
    }
    if (note) *note = "FLOWSTYLE_ISA: unknown value (avx2, avx512, avx512bf16 or auto); using the CPU's best";
    return best;
}

Isa kernel_isa() {
    static const Isa isa = [] {
        const char* note = nullptr;
        const Isa i = choose_isa(std::getenv("FLOWSTYLE_ISA"), avx512_available(), &note);
        if (note) std::fprintf(stderr, "warning: %s\n", note);
        return i;
    }();
    return isa;
}

bool bf16_supported() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    // -mavx512bf16 implies AVX512BW in GCC (the compiler may use its loads); every CPU with
    // AVX512_BF16 has it, but the check does not assume so.
    return detail::bf16_kernels_built() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512bf16");
#else
    return false;
#endif
}

bool choose_bf16(const char* env, bool bf16_ok) {
    if (!bf16_ok) return false;
    return !env || (std::strcmp(env, "avx2") != 0 && std::strcmp(env, "avx512") != 0);
}

bool bf16_available() {
    static const bool ok = choose_bf16(std::getenv("FLOWSTYLE_ISA"), bf16_supported());
    return ok;
}

const char* bf16_unavailable_reason() {
    if (bf16_available()) return nullptr;
    if (!detail::bf16_kernels_built()) return "this build has no bf16 kernels (the compiler did not take -mavx512bf16)";
    if (!bf16_supported()) return "this CPU has no AVX512_BF16 (bf16 dot products)";
    return "FLOWSTYLE_ISA rules out the AVX512_BF16 kernels (unset it, or set it to avx512bf16 or auto)";
}

}  // namespace fs::flow
