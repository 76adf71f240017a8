#include "arbitration/policy.hpp"

#include <gtest/gtest.h>

#include "thrown.hpp"

namespace pbi::arbitration {
namespace {

std::string error_of(const std::string& yaml)
{
    return testing::thrown<PolicyError>([&] { PolicyTree::parse(yaml, "p.yaml"); });
}

TEST(PolicyTree, Figure13FromTheBuiltinTree)
{
    const PolicyTree t = PolicyTree::builtin();
    Features f;
    f.task = "Goto";
    f.priority = Compare::kEqual;
    f.precondition = Precondition::kNone;
    f.same_postcondition = true;  // Goto(P1), Goto(P2): position, position
    Decision d = t.decide(f);
    EXPECT_EQ(d.outcome, Outcome::kOverride);
    EXPECT_EQ(d.rule, "same-postcondition");
    EXPECT_FALSE(d.drop_all);
    EXPECT_EQ(d.path, (std::vector<std::string>{"task=default", "priority=equal", "precondition=none", "postcondition=same"}));
    f.task = "Move";
    f.same_postcondition = false;  // position vs direction
    EXPECT_EQ(t.decide(f).outcome, Outcome::kPreemption);
    f.precondition = Precondition::kMet;
    EXPECT_EQ(t.decide(f).outcome, Outcome::kFifo);
    f.precondition = Precondition::kUnmet;
    EXPECT_EQ(t.decide(f).outcome, Outcome::kFifo);
}

TEST(PolicyTree, StopAndPriorities)
{
    const PolicyTree t = PolicyTree::builtin();
    Features f;
    f.task = "Stop";
    f.priority = Compare::kLower;  // even a lower-priority Stop
    Decision d = t.decide(f);
    EXPECT_EQ(d.outcome, Outcome::kOverride);
    EXPECT_TRUE(d.drop_all);
    EXPECT_EQ(d.rule, "stop");
    f.task = "Goto";
    EXPECT_EQ(t.decide(f).outcome, Outcome::kFifo);
    f.priority = Compare::kHigher;
    f.same_postcondition = true;
    EXPECT_EQ(t.decide(f).outcome, Outcome::kPreemption);  // Figure 11
}

TEST(PolicyTree, DeployFileDecidesAsTheBuiltinOneEverywhere)
{
    const PolicyTree file = PolicyTree::load(std::string(PBI_SOURCE_DIR) + "/deploy/arbitration-policy.yaml");
    const PolicyTree builtin = PolicyTree::builtin();
    EXPECT_EQ(file.rules(), builtin.rules());
    int n = 0;
    for (const char* task : {"Stop", "Goto", "Move"}) {
        for (auto p : {Compare::kHigher, Compare::kEqual, Compare::kLower}) {
            for (auto pre : {Precondition::kNone, Precondition::kMet, Precondition::kUnmet}) {
                for (bool same : {true, false}) {
                    Features f{task, "gui", p, pre, same};
                    const Decision a = file.decide(f), b = builtin.decide(f);
                    EXPECT_EQ(a.rule, b.rule);
                    EXPECT_EQ(a.outcome, b.outcome);
                    EXPECT_EQ(a.drop_all, b.drop_all);
                    ++n;
                }
            }
        }
    }
    EXPECT_EQ(n, 54);
}

TEST(PolicyTree, ErrorsNameTheLineAndTheValue)
{
    EXPECT_EQ(error_of("tree:\n  test: colour\n  default: {rule: a, outcome: fifo, reason: x}\n"),
              "p.yaml:2: tree: test 'colour' is not a feature (postcondition, precondition, priority, source, task)");
    EXPECT_EQ(error_of("tree:\n  test: priority\n  cases:\n    higher: {rule: a, outcome: fifo, reason: x}\n"),
              "p.yaml:2: tree: test 'priority' has no case for equal, lower and no 'default'");
    EXPECT_EQ(error_of("tree:\n  test: priority\n  cases:\n    bigger: {rule: a, outcome: fifo, reason: x}\n"),
              "p.yaml:4: tree: 'bigger' is not a value of priority (higher, equal, lower)");
    EXPECT_EQ(error_of("tree:\n  test: postcondition\n  cases:\n    same: {rule: a, outcome: fifo, reason: x}\n"
                       "    different: {rule: a, outcome: fifo, reason: y}\n"),
              "p.yaml:5: tree > postcondition=different: rule 'a' is named twice; rule names are unique");
    EXPECT_EQ(error_of("tree: {rule: a, outcome: queue, reason: x}\n"),
              "p.yaml:1: tree: outcome 'queue' is not one of fifo, preemption, override, reject");
    EXPECT_EQ(error_of("tree: {rule: a, outcome: fifo, reason: x, drop: all}\n"),
              "p.yaml:1: tree: 'drop' is for an override, not fifo");
    EXPECT_EQ(error_of("tree:\n  test: task\n  cases:\n    Stop: {rule: a, outcome: fifo, reason: x}\n"),
              "p.yaml:2: tree: test 'task' has open values and needs a 'default'");
    EXPECT_EQ(error_of("trees: 1\n"), "p.yaml:1: expected a map with the key 'tree' (see deploy/arbitration-policy.yaml)");
    EXPECT_EQ(error_of("tree: {rule: a, outcome: fifo}\n"), "p.yaml:1: key 'reason': expected a non-empty word");
    EXPECT_NE(error_of("tree: [\n").find("p.yaml:2: bad YAML"), std::string::npos);
    EXPECT_THROW(PolicyTree::load("/nonexistent/policy.yaml"), PolicyError);
}

}  // namespace
}  // namespace pbi::arbitration
