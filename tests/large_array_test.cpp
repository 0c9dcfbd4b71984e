// core/large_array.h: small arrays on the heap, big ones in pages faulted in up front by all
// worker threads; either way every element is there to write and read back, and a request the
// system cannot map is std::bad_alloc, not a crash later.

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

// 96 MiB and a part chunk: more than kMinMappedBytes, so mapped and populated in chunks.
TEST(LargeArray, MappedArraysArePopulatedToTheLastPage) {
    const std::uint64_t count =
        (LargeArray<std::uint64_t>::kMinMappedBytes + (32 << 20) + 24) / 8;
    LargeArray<std::uint64_t> a(count);
    ASSERT_EQ(a.size(), count);
    expect_every_element_holds_what_was_written(a);
    LargeArray<std::uint64_t> moved(std::move(a));
    EXPECT_EQ(moved.size(), count);
    EXPECT_EQ(moved[count - 1], static_cast<std::uint64_t>((count - 1) * 2654435761u));
}

TEST(LargeArray, AnImpossibleSizeIsBadAlloc) {
    EXPECT_THROW(LargeArray<char>(std::uint64_t(1) << 50), std::bad_alloc);
}

}  // namespace
}  // namespace sphereflake
