// AlignedVector: large buffers start on a 2 MiB boundary (where madvise can give them huge
// pages), small ones on 64 bytes; contents and growth behave as std::vector's.
#include "core/flow/aligned_vector.h"

#include <catch2/catch.hpp>

#include <cstdint>

using fs::flow::AlignedVector;

TEST_CASE("AlignedVector aligns large buffers to 2 MiB and small ones to 64 bytes", "[flow][huge_pages]") {
    AlignedVector<float> big(size_t(3) << 20, 1.5f);   // 12 MiB
    constexpr size_t kHuge = fs::flow::HugePageAllocator<float>::kHuge;   // 2 MiB
    CHECK(reinterpret_cast<uintptr_t>(big.data()) % kHuge == 0);
    CHECK(big.front() == 1.5f);
    CHECK(big.back() == 1.5f);
    AlignedVector<uint16_t> small(100, 7);
    CHECK(reinterpret_cast<uintptr_t>(small.data()) % 64 == 0);
    CHECK(small[99] == 7);
    AlignedVector<float> grown;
    for (int i = 0; i < 1 << 20; ++i) grown.push_back(float(i));   // reallocations cross the 2 MiB size
    CHECK(grown[123456] == 123456.0f);
    CHECK(reinterpret_cast<uintptr_t>(grown.data()) % kHuge == 0);
    // a zero-size request still gets a pointer that free() takes
    fs::flow::HugePageAllocator<float> alloc;
    float* p = alloc.allocate(0);
    CHECK(p != nullptr);
    CHECK(reinterpret_cast<uintptr_t>(p) % 64 == 0);
    alloc.deallocate(p, 0);
    // a request past what the address space holds fails as std::allocator's does
    CHECK_THROWS_AS(alloc.allocate(size_t(PTRDIFF_MAX)), std::bad_array_new_length);
}
