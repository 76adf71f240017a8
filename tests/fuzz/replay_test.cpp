// Replays every fuzz harness's seeds and its regression inputs (tests/fuzz/regressions/
// <harness>/*, crashes the fuzzers found, each fixed in its library) through the harness:
// none may crash, throw an undocumented exception or trap. Under the sanitizers (the
// fuzz build) a memory error fails it too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "harness.hpp"

namespace pbi::fuzz {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int replay(const Harness& h, const std::string& input) {
    return h.run(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
}

TEST(FuzzRegression, EveryHarnessHasSeeds) {
    ASSERT_FALSE(registry().empty());
    std::set<std::string> names;
    for (const auto& h : registry()) {
        EXPECT_TRUE(names.insert(h.name).second) << h.name << " registered twice";
        const auto seeds = h.seeds();
        EXPECT_FALSE(seeds.empty()) << h.name;
        for (const auto& s : seeds) {
            EXPECT_FALSE(s.empty()) << h.name << ": an empty seed (a repository file missing?)";
        }
    }
}

TEST(FuzzRegression, SeedsReplay) {
    for (const auto& h : registry()) {
        for (const auto& s : h.seeds()) {
            EXPECT_EQ(replay(h, s), 0) << h.name;
        }
    }
}

TEST(FuzzRegression, RegressionInputsReplay) {
    std::set<std::string> names;
    for (const auto& h : registry()) {
        names.insert(h.name);
        const fs::path dir = fs::path(PBI_FUZZ_REGRESSIONS) / h.name;
        if (!fs::is_directory(dir)) {
            continue;
        }
        for (const auto& e : fs::directory_iterator(dir)) {
            if (e.is_regular_file() && e.path().extension() != ".md") {
                SCOPED_TRACE(e.path().string());
                EXPECT_EQ(replay(h, read(e.path())), 0);
            }
        }
    }
    // Every regression folder belongs to a harness (a renamed harness keeps its inputs).
    for (const auto& e : fs::directory_iterator(PBI_FUZZ_REGRESSIONS)) {
        if (e.is_directory()) {
            EXPECT_TRUE(names.count(e.path().filename().string())) << e.path();
        }
    }
}

}  // namespace
}  // namespace pbi::fuzz
