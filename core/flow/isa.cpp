#include "core/flow/isa.h"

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
    if (std::strcmp(env, "avx512") == 0) {
        if (!avx512_ok && note) *note = "FLOWSTYLE_ISA=avx512: this CPU or build has no AVX-512 kernels; using avx2";
        return best;
    }
    if (note) *note = "FLOWSTYLE_ISA: unknown value (avx2, avx512 or auto); using the CPU's best";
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

}  // namespace fs::flow
