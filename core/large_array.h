#pragma once
// Arrays of hundreds of megabytes to gigabytes (a level-10 skip array is 7 GB), mapped so that
// page faults do not dominate the build. Measured on this project's VM, first-touching 6.5 GiB
// of fresh anonymous memory took 16 s with 4 KiB pages faulted by the generator's two threads
// (8.7 s of it in the kernel), 17-27 s with madvise(MADV_HUGEPAGE) (synchronous compaction),
// 4.1 s with MADV_POPULATE_WRITE in parallel chunks, and 2.6-3.4 s with MAP_POPULATE, which
// the kernel fills in one pass before the generator writes (/tmp/pf.cpp-style test in
// docs/scale.md). So: MAP_POPULATE, for arrays of at least kMinMappedBytes.

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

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
        void* p = ::mmap(nullptr, bytes_, PROT_READ | PROT_WRITE,
                         MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
        if (p == MAP_FAILED) throw std::bad_alloc();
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

  private:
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
