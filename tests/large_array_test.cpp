// core/large_array.h: small arrays on the heap, big ones in pages faulted in up front by all
// worker threads, from a huge-page boundary; either way every element is there to write and
// read back, and a request the system cannot map is std::bad_alloc, not a crash later.

#include <cstdint>
#include <new>

#include <gtest/gtest.h>

#include "core/large_array.h"

namespace sphereflake {
namespace {

template <typename T>
void expect_every_element_holds_what_was_written(LargeArray<T>& a) {
    for (std::uint64_t i = 0; i < a.size(); ++i) a[i] = static_cast<T>(i * 2654435761u);
    std::uint64_t wrong = 0;
    for (std::uint64_t i = 0; i < a.size(); ++i)
        wrong += a[i] != static_cast<T>(i * 2654435761u);
    EXPECT_EQ(wrong, 0u);
}

TEST(LargeArray, SmallArraysLiveOnTheHeap) {
    LargeArray<std::uint32_t> a(1000);
    ASSERT_EQ(a.size(), 1000u);
    expect_every_element_holds_what_was_written(a);
}

// A chunk and a part: mapped (more than kMinMappedBytes) and populated in chunks.
TEST(LargeArray, MappedArraysArePopulatedToTheLastPage) {
    const std::uint64_t count =
        (LargeArray<std::uint64_t>::kPopulateChunk + (32 << 20) + 24) / 8;
    LargeArray<std::uint64_t> a(count);
    ASSERT_EQ(a.size(), count);
    expect_every_element_holds_what_was_written(a);
    LargeArray<std::uint64_t> moved(std::move(a));
    EXPECT_EQ(moved.size(), count);
    EXPECT_EQ(moved[count - 1], static_cast<std::uint64_t>((count - 1) * 2654435761u));
}

// So that every whole 2 MiB of it can be one huge page; the bytes past the last whole page
// are there too.
TEST(LargeArray, MappedArraysStartOnAHugePageBoundary) {
    for (const std::uint64_t count : {LargeArray<std::uint8_t>::kMinMappedBytes,
                                      LargeArray<std::uint8_t>::kMinMappedBytes * 3 + 4097}) {
        LargeArray<std::uint8_t> a(count);
        EXPECT_EQ(
            reinterpret_cast<std::uintptr_t>(a.data()) % LargeArray<std::uint8_t>::kHugePage,
            0u)
            << count << " bytes";
        expect_every_element_holds_what_was_written(a);
    }
}

TEST(LargeArray, AnImpossibleSizeIsBadAlloc) {
    EXPECT_THROW(LargeArray<char>(std::uint64_t(1) << 50), std::bad_alloc);
}

}  // namespace
}  // namespace sphereflake
