// The row kernels' instruction set: FLOWSTYLE_ISA's rule, the names, and that the process's
// choice follows it (ctest runs the flow's kernel and thread tests once more under
// FLOWSTYLE_ISA=avx2, tests/CMakeLists.txt).
#include "core/flow/isa.h"
#include "core/flow/kernels.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

using fs::flow::Isa;

TEST_CASE("FLOWSTYLE_ISA picks the row kernels' instruction set", "[flow][isa]") {
    using fs::flow::choose_isa;
    const char* note = "unset";
    for (bool ok : {false, true}) {
        const Isa best = ok ? Isa::Avx512 : Isa::Avx2;
        CHECK(choose_isa(nullptr, ok, &note) == best);
        CHECK(note == nullptr);
        CHECK(choose_isa("", ok) == best);
        CHECK(choose_isa("auto", ok) == best);
        CHECK(choose_isa("avx2", ok, &note) == Isa::Avx2);
        CHECK(note == nullptr);
        CHECK(choose_isa("avx512", ok, &note) == best);
        CHECK((note != nullptr) == !ok);   // asked for what cannot run: a warning
        CHECK(choose_isa("sse9", ok, &note) == best);
        CHECK(note != nullptr);
    }
    CHECK(std::string(fs::flow::isa_name(Isa::Avx2)) == "avx2");
    CHECK(std::string(fs::flow::isa_name(Isa::Avx512)) == "avx512");
}

TEST_CASE("the process runs the instruction set the rule gives, and packed rows only on AVX-512", "[flow][isa]") {
    const Isa isa = fs::flow::kernel_isa();
    CHECK(isa == fs::flow::choose_isa(std::getenv("FLOWSTYLE_ISA"), fs::flow::avx512_available()));
    CHECK(fs::flow::kernel_isa() == isa);   // decided once
    if (isa == Isa::Avx512) CHECK(fs::flow::avx512_available());
    CHECK(fs::flow::kernels::packed_rows() == (isa == Isa::Avx512));
}

TEST_CASE("FLOWSTYLE_ISA and the CPU decide whether bf16 may run", "[flow][isa][bf16]") {
    using fs::flow::choose_bf16;
    for (const char* env : {(const char*)nullptr, "", "auto", "avx512bf16", "avx2", "avx512", "sse9"}) {
        INFO("FLOWSTYLE_ISA=" << (env ? env : "(unset)"));
        CHECK_FALSE(choose_bf16(env, false));   // never where the CPU or build lacks it
        const bool ruled_out = env && (std::string(env) == "avx2" || std::string(env) == "avx512");
        CHECK(choose_bf16(env, true) == !ruled_out);
    }
    const Isa none = fs::flow::choose_isa("avx512bf16", false), some = fs::flow::choose_isa("avx512bf16", true);
    CHECK(none == Isa::Avx2);
    CHECK(some == Isa::Avx512);
    // The process's answer follows the rule, and says why not.
    const bool ok = fs::flow::bf16_available();
    CHECK(ok == choose_bf16(std::getenv("FLOWSTYLE_ISA"), fs::flow::bf16_supported()));
    CHECK((fs::flow::bf16_unavailable_reason() == nullptr) == ok);
    if (!ok) CHECK(std::string(fs::flow::bf16_unavailable_reason()).size() > 10);
}
