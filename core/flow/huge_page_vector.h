// HugePageVector: std::vector whose large buffers (2 MiB and more) sit on 2 MiB pages where
// the kernel offers them (transparent huge pages in "madvise" mode, Debian's default, give
// them only to memory that asks with madvise(MADV_HUGEPAGE)). Smaller buffers are 64-byte
// aligned, like AlignedVector's.
//
// Why: batch-1 wen2021 synthesis streams 172-345 MB of packed weights per frame
// (packed_gemv.h). On 4 KiB pages each thread's stream crosses a page every 4 KiB, where the
// hardware prefetcher stops and the TLB misses; on 2 MiB pages once every 2 MiB.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include <sys/mman.h>

namespace fs::flow {

template <class T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr size_t kHuge = size_t(2) << 20;

    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}

    T* allocate(size_t n) {
        const size_t bytes = n * sizeof(T);
        const size_t align = bytes >= kHuge ? kHuge : 64;
        const size_t rounded = (bytes + align - 1) / align * align;   // aligned_alloc wants a multiple
        void* p = std::aligned_alloc(align, rounded == 0 ? align : rounded);
        if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
        if (align == kHuge) madvise(p, rounded, MADV_HUGEPAGE);   // advice only: 4 KiB pages if refused
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t) { std::free(p); }

    template <class U>
    bool operator==(const HugePageAllocator<U>&) const { return true; }
    template <class U>
    bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace fs::flow
