// cli/huge_pages.cpp, keybake's operator new (linked into this test binary as into keybake):
// blocks of 512 KiB and more start on a 2 MiB boundary and carry the kernel's huge page
// advice.
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/fixtures.h"

namespace {

constexpr uintptr_t kHugePage = uintptr_t(2) << 20;

// The smaps field `key` (e.g. "THPeligible:") of the mapping holding `p`; -1 when not found.
long smaps_field(const void* p, const std::string& key) {
    std::ifstream smaps("/proc/self/smaps");
    std::string line;
    bool inside = false;
    const uintptr_t at = reinterpret_cast<uintptr_t>(p);
    while (std::getline(smaps, line)) {
        uintptr_t lo = 0, hi = 0;
        char dash = 0;
        std::istringstream range(line);
        if (range >> std::hex >> lo >> dash >> hi && dash == '-' &&
            line.find(':') > line.find(' ')) {
            inside = lo <= at && at < hi;
            continue;
        }
        if (inside && line.rfind(key, 0) == 0) return std::stol(line.substr(key.size()));
    }
    return -1;
}

std::string thp_mode() {
    std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string s;
    std::getline(f, s);
    return s;
}

}  // namespace

TEST(HugePages, LargeBlocksStartOnAHugePageAndAreAdvisedSo) {
    if (kb::test::address_sanitizer_build())
        GTEST_SKIP() << "AddressSanitizer's operator new is in use";
    std::unique_ptr<char[]> block(new char[8 << 20]);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(block.get()) % kHugePage, 0u);
    std::vector<float> positions(3 * 232000);  // a dense character's positions: 2.8 MB
    EXPECT_EQ(reinterpret_cast<uintptr_t>(positions.data()) % kHugePage, 0u);
    std::vector<float> uvs(2 * 127089);  // a 127k-vertex character's texture coordinates: 1 MB
    EXPECT_EQ(reinterpret_cast<uintptr_t>(uvs.data()) % kHugePage, 0u);
    const std::string mode = thp_mode();
    if (mode.find("[madvise]") == std::string::npos && mode.find("[always]") == std::string::npos)
        GTEST_SKIP() << "transparent huge pages are off here: " << mode;
    EXPECT_EQ(smaps_field(block.get(), "THPeligible:"), 1);
    // The tail past the last whole huge page too (the block is rounded up to one).
    EXPECT_EQ(smaps_field(positions.data() + positions.size() - 1, "THPeligible:"), 1);
    EXPECT_EQ(smaps_field(uvs.data() + uvs.size() - 1, "THPeligible:"), 1);
}

TEST(HugePages, SmallBlocksAndEveryFormOfNewAndDeleteWork) {
    std::unique_ptr<int> one(new int(7));
    EXPECT_EQ(*one, 7);
    std::unique_ptr<int[]> many(new int[100]());
    EXPECT_EQ(many[99], 0);
    int* maybe = new (std::nothrow) int[16];
    ASSERT_NE(maybe, nullptr);
    delete[] maybe;
    std::vector<double> grown;
    for (int i = 0; i < 1 << 20; ++i) grown.push_back(i);  // through the threshold and past it
    EXPECT_EQ(grown[12345], 12345.0);
    grown.clear();
    grown.shrink_to_fit();
    std::string s(3 << 20, 'x');
    EXPECT_EQ(s.back(), 'x');
}
