// Image regression against the 2005 program's own pictures (tests/data).

#include <string>

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace sphereflake {
namespace {

struct ReferenceImage {
    int level;
    int size;
    std::string file() const {
        return test::reference_dir() + "/flake2005_l" + std::to_string(level) + "_" +
               std::to_string(size) + ".pgm";
    }
};

void PrintTo(const ReferenceImage& ref, std::ostream* os) {
    *os << "level " << ref.level << ", " << ref.size << "^2";
}

const ReferenceImage kReferences[] = {{3, 128}, {4, 256}, {5, 512}};

struct PixelDifferences {
    std::size_t differing = 0;
    std::size_t over_16 = 0;
    std::size_t total = 0;
};

PixelDifferences compare_with_reference(const std::string& key, const ReferenceImage& ref) {
    int width = 0, height = 0;
    const std::vector<int> expected = test::read_grey_levels(ref.file(), 256, &width, &height);
    EXPECT_EQ(width, ref.size);
    EXPECT_EQ(height, ref.size);
    const std::vector<std::uint8_t> actual =
        test::render_with(key, ref.level, View{ref.size, ref.size, 4}).pixels_8bit();
    PixelDifferences d;
    d.total = actual.size();
    for (std::size_t i = 0; i < actual.size() && i < expected.size(); ++i) {
        const int diff = std::abs(int(actual[i]) - expected[i]);
        d.differing += diff != 0;
        d.over_16 += diff > 16;
    }
    return d;
}

class ReferenceImageTest : public testing::TestWithParam<ReferenceImage> {};

TEST_P(ReferenceImageTest, SkipArray2005IsBitIdentical) {
    const PixelDifferences d = compare_with_reference("skiparray-2005", GetParam());
    EXPECT_EQ(d.differing, 0u) << "of " << d.total << " pixels";
}

// SCENE.md: a correct robust float renderer differs in about 0.03% of pixels at level 4 and
// 0.09% at level 5; the budget is 0.2% differing at all and 0.1% by more than 16 of 255.
TEST_P(ReferenceImageTest, SkipArrayIsWithinTheFloatTolerance) {
    const PixelDifferences d = compare_with_reference("skiparray", GetParam());
    EXPECT_LE(d.differing, d.total * 2 / 1000) << d.differing << " of " << d.total;
    EXPECT_LE(d.over_16, d.total / 1000) << d.over_16 << " of " << d.total;
    std::printf("skiparray level %d: %zu of %zu pixels differ, %zu by more than 16\n",
                GetParam().level, d.differing, d.total, d.over_16);
}

INSTANTIATE_TEST_SUITE_P(Reference, ReferenceImageTest, testing::ValuesIn(kReferences),
                         [](const auto& info) {
                             return "level" + std::to_string(info.param.level) + "_" +
                                    std::to_string(info.param.size);
                         });

// The 2005 oracle too, on the two smaller references (512^2 at level 5 takes it a minute).
TEST(ReferenceImage, BruteForce2005IsBitIdentical) {
    for (const ReferenceImage& ref : {kReferences[0], kReferences[1]}) {
        const PixelDifferences d = compare_with_reference("bruteforce-2005", ref);
        EXPECT_EQ(d.differing, 0u) << "level " << ref.level << ": of " << d.total << " pixels";
    }
}

}  // namespace
}  // namespace sphereflake
