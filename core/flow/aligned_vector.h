// AlignedVector: the flow's numeric buffers. std::vector with an allocator that puts small
// buffers on 64-byte boundaries and large ones (2 MiB and more) on 2 MiB pages where the
// kernel offers them (transparent huge pages in "madvise" mode, Debian's default, give them
// only to memory that asks with madvise(MADV_HUGEPAGE)). Every buffer the kernels read is
// one of these.
//
// Why aligned: Eigen's vectorised reductions and matrix-vector products start at the first
// aligned element, so in a buffer of unknown alignment the order of a sum, and the result's
// last bits, would depend on where the heap put it. 64 bytes covers every vector width the
// kernels use (Eigen's own allocator gives 32 with AVX2; the first element is aligned on
// both, so sums come out the same).
//
// Why huge pages: the big buffers are streamed. Batch-1 wen2021 synthesis reads 172-345 MB
// of packed weights per frame (packed_gemv.h); a training step's backward pass reads the
// forward pass's activations (hundreds of MB at compact's batch of 256) long after they left
// the caches. On 4 KiB pages each stream crosses a page every 4 KiB, where the hardware
// prefetcher stops and the TLB misses; on 2 MiB pages once every 2 MiB.
#pragma once

#include <cstddef>
#include <cstdint>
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
        // As std::allocator past its max_size (halved: room for the rounding below).
        if (n > PTRDIFF_MAX / sizeof(T) / 2) throw std::bad_array_new_length();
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
using AlignedVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace fs::flow
