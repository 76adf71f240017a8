// record::compare_outputs on hand-made samples: every kind of difference is reported with
// its topic, index and field, tolerances and ignores apply by glob, and the JSON-lines
// file round-trips and names the bad line.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "record/compare.hpp"

namespace pbi::record {
namespace {

using J = nlohmann::ordered_json;

Observed gesture(double x, const std::string& id = "g1")
{
    return {"pbi/gesture", J{{"event_id", id}, {"symbol", "Point"}, {"parameters", J::array({J{{"x", x}}})}}};
}

TEST(CompareOutputs, EqualSamplesMatch)
{
    EXPECT_TRUE(compare_outputs({gesture(1.0)}, {gesture(1.0)}, {}).empty());
}

TEST(CompareOutputs, NumbersWithinTheirToleranceMatchAndOthersAreReported)
{
    CompareRules rules;
    rules.tolerances = {{"pbi/gesture:parameters.*.x", 0.05}};
    EXPECT_TRUE(compare_outputs({gesture(1.0)}, {gesture(1.04)}, rules).empty());
    const auto r = compare_outputs({gesture(1.0)}, {gesture(1.2)}, rules);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0], "pbi/gesture #0 parameters.0.x: expected 1, got 1.2 (tolerance 0.05)");
    // Without the rule the default (exact) applies.
    EXPECT_EQ(compare_outputs({gesture(1.0)}, {gesture(1.04)}, {}).size(), 1u);
}

TEST(CompareOutputs, IgnoredFieldsAreLeftOut)
{
    CompareRules rules;
    rules.ignore = {"*:event_id"};
    EXPECT_TRUE(compare_outputs({gesture(1.0, "a")}, {gesture(1.0, "b")}, rules).empty());
    EXPECT_EQ(compare_outputs({gesture(1.0, "a")}, {gesture(1.0, "b")}, {})[0],
              "pbi/gesture #0 event_id: expected \"a\", got \"b\"");
}

TEST(CompareOutputs, MissingAndExtraSamplesAndFieldsAreReported)
{
    auto r = compare_outputs({gesture(1.0), gesture(2.0)}, {gesture(1.0)}, {});
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0], "pbi/gesture: expected 2 samples, got 1");
    r = compare_outputs({}, {Observed{"pbi/speech", J{{"a", 1}}}}, {});
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0], "pbi/speech: expected 0 samples, got 1");
    Observed extra = gesture(1.0);
    extra.sample["more"] = 3;
    r = compare_outputs({gesture(1.0)}, {extra}, {});
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0], "pbi/gesture #0 more: not expected, got 3");
    Observed shorter = gesture(1.0);
    shorter.sample["parameters"] = J::array();
    EXPECT_EQ(compare_outputs({gesture(1.0)}, {shorter}, {})[0],
              "pbi/gesture #0 parameters: expected 1 elements, got 0");
    Observed retyped = gesture(1.0);
    retyped.sample["symbol"] = 7;
    EXPECT_EQ(compare_outputs({gesture(1.0)}, {retyped}, {})[0], "pbi/gesture #0 symbol: expected \"Point\", got 7");
}

TEST(CompareOutputs, TopicsAreComparedIndependentlyInTheirOwnOrder)
{
    const Observed s{"pbi/speech", J{{"w", "stop"}}};
    EXPECT_TRUE(compare_outputs({gesture(1.0), s, gesture(2.0)}, {s, gesture(1.0), gesture(2.0)}, {}).empty());
    EXPECT_FALSE(compare_outputs({gesture(1.0), gesture(2.0)}, {gesture(2.0), gesture(1.0)}, {}).empty());
}

TEST(CompareOutputs, ReportsAreCappedWithACount)
{
    std::vector<Observed> e, a;
    for (int i = 0; i < 30; ++i) {
        e.push_back(gesture(i));
        a.push_back(gesture(i + 1));
    }
    const auto r = compare_outputs(e, a, {}, 5);
    ASSERT_EQ(r.size(), 6u);
    EXPECT_EQ(r.back(), "... and 25 more differences");
}

TEST(ObservedFile, RoundTripsAndNamesTheBadLine)
{
    const auto path = std::filesystem::temp_directory_path() / ("pbi-compare-" + std::to_string(::getpid()) + ".jsonl");
    write_observed(path, {gesture(1.5), Observed{"pbi/speech", J{{"w", "stop"}}}});
    const auto back = read_observed(path);
    ASSERT_EQ(back.size(), 2u);
    EXPECT_TRUE(compare_outputs({gesture(1.5), Observed{"pbi/speech", J{{"w", "stop"}}}}, back, {}).empty());
    std::ofstream(path, std::ios::app) << "{\"topic\": 3}\n";
    try {
        read_observed(path);
        FAIL() << "a bad line was accepted";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path.string() + ":3: expected"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
}

// A fixture's expected.jsonl rewritten on a failing disk (base::FaultyFileSystem): the
// error names the file and the reason, and the baseline stays the old one.
TEST(ObservedFile, ADiskThatFailsAtAnyStepOfARewriteKeepsTheOldBaseline)
{
    using Fault = base::FaultyFileSystem::Fault;
    const std::string path =
        (std::filesystem::temp_directory_path() / ("pbi-compare-faults-" + std::to_string(::getpid()) + ".jsonl")).string();
    base::FaultyFileSystem disk;
    write_observed(path, {gesture(1.5)}, disk);
    for (const auto& [fault, reason] : {std::pair{Fault::kShortWrite, ": write failed: No space left on device"},
                                        std::pair{Fault::kFailedSync, ": fsync failed: Input/output error"},
                                        std::pair{Fault::kFailedRename, ": rename failed: Invalid cross-device link"}}) {
        disk.arm(fault);
        try {
            write_observed(path, {gesture(2.5), gesture(3.5)}, disk);
            ADD_FAILURE() << "the rewrite succeeded on a failing disk";
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();
            EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
        }
        const auto back = read_observed(path);
        ASSERT_EQ(back.size(), 1u);
        EXPECT_TRUE(compare_outputs({gesture(1.5)}, back, {}).empty());
    }
    disk.arm(Fault::kCrashBeforeRename);
    EXPECT_THROW(write_observed(path, {gesture(2.5)}, disk), base::FaultyFileSystem::SimulatedCrash);
    EXPECT_EQ(read_observed(path).size(), 1u);
    EXPECT_EQ(disk.fired(), 4u);
    (void)base::remove_stale_temporaries(disk, path);
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace pbi::record
