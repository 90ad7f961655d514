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
