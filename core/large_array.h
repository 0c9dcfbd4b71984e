#pragma once
// Arrays of hundreds of megabytes to gigabytes (a level-10 skip array is 7 GB), mapped so that
// page faults do not dominate the build. The kernel's work to hand out fresh pages (clearing
// them, charging them, filling page tables) is most of a level-10 build, and on this
// project's VM it varies from run to run by up to 5x. Measured with tools/first_touch.cpp
// and level-10 builds (docs/scale.md, "Building at memory speed"): faulting 4 KiB pages from
// the generator's threads and madvise(MADV_HUGEPAGE) (synchronous compaction) each had runs
// many times slower than the rest; MAP_POPULATE fills every page in one pass but on one
// thread, while the other core waits; MADV_POPULATE_WRITE on 64 MiB chunks from all worker
// threads does the same work in parallel (level-10 flake-wide build 1.5-3.2 s, against
// 1.9-5.3 s with MAP_POPULATE). So: that, for arrays of at least kMinMappedBytes.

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
    static constexpr std::size_t kMinMappedBytes = std::size_t(64) << 20;

    LargeArray() = default;
    explicit LargeArray(std::uint64_t count) : count_(count), bytes_(count * sizeof(T)) {
        if (bytes_ == 0) return;
        if (bytes_ < kMinMappedBytes) {
            data_ = static_cast<T*>(::operator new(bytes_, std::align_val_t(alignof(T))));
            return;
        }
        void* p =
            ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw std::bad_alloc();
        if (!populate(static_cast<char*>(p), bytes_)) {
            ::munmap(p, bytes_);
            throw std::bad_alloc();
        }
        data_ = static_cast<T*>(p);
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
    /// Faults every page of [p, p + bytes) in, chunk by chunk on all worker threads; false
    /// when the system has not the memory. A kernel without MADV_POPULATE_WRITE (before
    /// 5.14) gets each page written once instead.
    static bool populate(char* p, std::size_t bytes) {
        constexpr std::size_t kChunk = std::size_t(64) << 20;
        std::atomic<bool> ok{true};
        tbb::parallel_for(std::size_t(0), (bytes + kChunk - 1) / kChunk, [&](std::size_t i) {
            char* begin = p + i * kChunk;
            const std::size_t length = std::min(kChunk, bytes - i * kChunk);
            if (::madvise(begin, length, MADV_POPULATE_WRITE) == 0) return;
            if (errno != EINVAL) {
                ok = false;
                return;
            }
            for (std::size_t at = 0; at < length; at += 4096) begin[at] = 0;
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
