// Two robots (deploy/tworobots.launch, deploy/scenarios/tworobots.yaml), every service in
// its own process: yellow starts at home, green at (1.0, 1.2). The person points and says
// "yellow robot go there", then "green robot go home". Checked: the arbiter ran a Goto for
// yellow and a GoHome for green and nothing else; on the simulations' ground truth, each
// robot moved only while its own command ran (yellow's motion is over before green's
// begins), yellow truly ends at the pointed place and green at home.
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "e2e_run.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

constexpr double kTargetX = 1.5, kTargetY = -1.0;  // deploy/scenarios/tworobots.yaml
constexpr double kGreenX = 1.0, kGreenY = 1.2;     // deploy/robot-green.yaml's start

std::set<std::string> tasks_run(const std::vector<msg::ArbitrationStatus>& decisions)
{
    std::set<std::string> tasks;
    for (const auto& d : decisions) {
        if (!d.running().empty()) tasks.insert(d.running()[0].task());
    }
    return tasks;
}

TEST(TwoRobots, YellowGoesThereGreenGoesHomeEachLeavesTheOtherStill)
{
    ServiceRig rig("tworobots");
    // deploy/tworobots.launch with the test's own program library.
    std::ifstream in(ServiceRig::deploy("tworobots.launch"));
    ASSERT_TRUE(in) << "deploy/tworobots.launch";
    std::ostringstream out;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("pbi-interpret ", 0) == 0) line += " --library " + (rig.dir() / "programs.pb").string();
        out << line << "\n";
    }
    const std::string launch = rig.write("tworobots.launch", out.str());
    e2e::TruthObserver truth(rig.bus());
    e2e::DecisionObserver arbiter(rig.bus());

    const e2e::LaunchRun run = e2e::run_launch(launch, PBI_SOURCE_DIR, rig.env());
    ASSERT_EQ(run.code, std::optional<int>(0)) << "pbi up (pbi-user's exit ends it):\n" << run.steps << run.tail();
    ASSERT_TRUE(run.done) << run.steps;

    // The arbiter's decisions: one task per robot, the one addressed to it.
    const auto yellow_decisions = arbiter.decisions("yellow");
    const auto green_decisions = arbiter.decisions("green");
    EXPECT_EQ(tasks_run(yellow_decisions), std::set<std::string>{"Goto"}) << e2e::DecisionObserver::trace(yellow_decisions);
    EXPECT_EQ(tasks_run(green_decisions), std::set<std::string>{"GoHome"}) << e2e::DecisionObserver::trace(green_decisions);
    EXPECT_TRUE(arbiter.decisions("cye").empty()) << "nothing was addressed to the default robot id";

    // The ground truth: where each started and ended, and when each moved.
    const auto yellow = truth.samples("yellow");
    const auto green = truth.samples("green");
    ASSERT_GE(yellow.size(), 2u) << "yellow never moved (or sent no pbi/sim/truth)";
    ASSERT_GE(green.size(), 2u) << "green never moved (or sent no pbi/sim/truth)";
    EXPECT_LT(std::hypot(yellow.front().truth.pose().x(), yellow.front().truth.pose().y()), 0.01);
    EXPECT_LT(std::hypot(green.front().truth.pose().x() - kGreenX, green.front().truth.pose().y() - kGreenY), 0.01);
    const auto& y_end = yellow.back().truth.pose();
    const auto& g_end = green.back().truth.pose();
    EXPECT_LT(std::hypot(y_end.x() - kTargetX, y_end.y() - kTargetY), 0.3)
        << "yellow truly ended at " << y_end.x() << ", " << y_end.y();
    EXPECT_LT(std::hypot(g_end.x(), g_end.y()), 0.1) << "green truly ended at " << g_end.x() << ", " << g_end.y();
    // A sample is kept only when the robot moved (by a millimetre): yellow's last move
    // comes before green's first, so each stood still while the other drove.
    EXPECT_LT(yellow.back().received, green[1].received) << "green moved while yellow was driving";
    const auto y_last = truth.last("yellow");
    ASSERT_TRUE(y_last);
    EXPECT_LT(std::hypot(y_last->pose().x() - y_end.x(), y_last->pose().y() - y_end.y()), 1e-3)
        << "yellow moved after its Goto";

    // And each robot's odometry agrees with its truth.
    for (const char* robot : {"yellow", "green"}) {
        const auto believed = arbiter.state(robot);
        const auto t = truth.last(robot);
        ASSERT_TRUE(believed && t) << robot;
        EXPECT_LT(std::hypot(t->pose().x() - believed->pose().x(), t->pose().y() - believed->pose().y()), 0.3) << robot;
        std::printf("tworobots: %s truly at %.3f %.3f, believes %.3f %.3f\n", robot, t->pose().x(), t->pose().y(),
                    believed->pose().x(), believed->pose().y());
    }
}

}  // namespace
}  // namespace pbi::testing
