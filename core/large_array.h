#pragma once
// Arrays of megabytes to gigabytes (a level-10 skip array is 7 GB), mapped so that page faults
// do not dominate the build and the walks' reads do not wait on the TLB. The kernel's work to
// hand out fresh pages (clearing them, charging them, filling page tables) is most of a
// level-10 build, and on this project's VM it varies from run to run by up to 5x. Measured
// with tools/first_touch.cpp and level-10 builds (docs/scale.md, "Building at memory speed"):
// faulting 4 KiB pages from the generator's threads had runs many times slower than the rest;
// MAP_POPULATE fills every page in one pass but on one thread, while the other core waits;
// MADV_POPULATE_WRITE on 64 MiB chunks from all worker threads does the same work in parallel.
// So: that, for arrays of at least kMinMappedBytes, in a mapping that starts on a 2 MiB
// boundary and asks for transparent huge pages (MADV_HUGEPAGE), as Embree asks for its own
// allocations: a level-8 flake-wide walk reads 62 MiB of families, which 4 KiB pages spread
// over 15,800 TLB entries and 2 MiB pages over 31. Measured (docs/experiments.md,
// 2026-12-20, session 12): level-9 reflection rays 6% faster, level-9 and level-10 builds
// faster. Where the kernel has no free 2 MiB blocks, it compacts memory for them or falls
// back to 4 KiB pages (docs/scale.md: that made session 3's VM slower in some runs).

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

#include <tbb/parallel_for.h>

#ifndef MADV_POPULATE_WRITE
#define MADV_POPULATE_WRITE 23  // Linux 5.14; older headers lack the name
#endif

namespace sphereflake {

/// An uninitialised array of T in pre-faulted pages (or the heap, when small). Move-only; the
/// pages go back to the system on destruction.
template <typename T>
class LargeArray {
    // Elements are never constructed (the caller writes each one before reading it), so
    // nothing may need destroying. (GLM's vectors, built with GLM_FORCE_CTOR_INIT, are not
    // trivially constructible: `new T[n]` would zero every byte first, in one thread.)
    static_assert(std::is_trivially_destructible_v<T>);

  public:
    /// From this size up an array is mapped (two huge pages: smaller ones gain nothing).
    static constexpr std::size_t kMinMappedBytes = std::size_t(4) << 20;
    static constexpr std::size_t kPage = 4096;
    static constexpr std::size_t kHugePage = std::size_t(2) << 20;
    /// What each worker thread populates at a time.
    static constexpr std::size_t kPopulateChunk = std::size_t(64) << 20;

    LargeArray() = default;
    explicit LargeArray(std::uint64_t count) : count_(count), bytes_(count * sizeof(T)) {
        if (bytes_ == 0) return;
        if (bytes_ < kMinMappedBytes) {
            data_ = static_cast<T*>(::operator new(bytes_, std::align_val_t(alignof(T))));
            return;
        }
        char* p = map_aligned(bytes_);
        if (!p) throw std::bad_alloc();
        ::madvise(p, bytes_, MADV_HUGEPAGE);  // a hint: without THP the pages stay 4 KiB
        if (!populate(p, bytes_)) {
            ::munmap(p, bytes_);
            throw std::bad_alloc();
        }
        data_ = reinterpret_cast<T*>(p);
        mapped_ = true;
    }
    LargeArray(LargeArray&& o) noexcept { swap(o); }
    LargeArray& operator=(LargeArray&& o) noexcept {
        LargeArray(std::move(o)).swap(*this);
        return *this;
    }
    ~LargeArray() {
        if (!data_) return;
        if (mapped_)
            ::munmap(data_, bytes_);
        else
            ::operator delete(data_, std::align_val_t(alignof(T)));
    }

    T* data() { return data_; }
    const T* data() const { return data_; }
    T& operator[](std::uint64_t i) { return data_[i]; }
    const T& operator[](std::uint64_t i) const { return data_[i]; }
    std::uint64_t size() const { return count_; }
    /// Bytes allocated for the elements (what a backend reports as its memory).
    std::uint64_t bytes() const { return bytes_; }

  private:
    /// `bytes` of fresh memory starting on a huge-page boundary (so that every whole 2 MiB
    /// of it can be one page), or nullptr.
    static char* map_aligned(std::size_t bytes) {
        const std::size_t reserved = bytes + kHugePage;
        void* r = ::mmap(nullptr, reserved, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                         -1, 0);
        if (r == MAP_FAILED) return nullptr;
        char* const base = static_cast<char*>(r);
        const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(base);
        char* const p = base + ((kHugePage - at % kHugePage) % kHugePage);
        if (p > base) ::munmap(base, static_cast<std::size_t>(p - base));
        char* const end = p + (bytes + kPage - 1) / kPage * kPage;
        if (end < base + reserved)
            ::munmap(end, static_cast<std::size_t>(base + reserved - end));
        return p;
    }

    /// Faults every page of [p, p + bytes) in, chunk by chunk on all worker threads; false
    /// when the system has not the memory. A kernel without MADV_POPULATE_WRITE (before
    /// 5.14) gets each page written once instead.
    static bool populate(char* p, std::size_t bytes) {
        std::atomic<bool> ok{true};
        tbb::parallel_for(
            std::size_t(0), (bytes + kPopulateChunk - 1) / kPopulateChunk, [&](std::size_t i) {
                char* begin = p + i * kPopulateChunk;
                const std::size_t length = std::min(kPopulateChunk, bytes - i * kPopulateChunk);
                if (::madvise(begin, length, MADV_POPULATE_WRITE) == 0) return;
                if (errno != EINVAL) {
                    ok = false;
                    return;
                }
                for (std::size_t at = 0; at < length; at += kPage) begin[at] = 0;
            });
        return ok;
    }

    void swap(LargeArray& o) noexcept {
        std::swap(data_, o.data_), std::swap(count_, o.count_), std::swap(bytes_, o.bytes_);
        std::swap(mapped_, o.mapped_);
    }

    T* data_ = nullptr;
    std::uint64_t count_ = 0;
    std::size_t bytes_ = 0;
    bool mapped_ = false;
};

}  // namespace sphereflake
