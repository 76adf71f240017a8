// Thesis scenario 2 (Figure 26, deploy/scenarios/scenario2.yaml) with every service in
// its own process: "program two"; "vacuum on"; both hands point at two corners + "cover
// this area"; the robot sweeps it and its vacuum takes up the pellets along the box's
// lower edge; "complete"; home; "execute program two", interrupted by "stop" half-way
// through the area, and continued by executing it again. Checked: the stored program
// (Vacuum on, AreaCoverage with the two pointed corners), the arbiter's decisions (Stop
// overrides the running program; the program run again completes), the pellets the
// simulation counts (they grow during the sweep, each taken where the robot truly was in
// the area) and where the robot truly ends.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "e2e_run.hpp"
#include "robot/world.hpp"
#include "service_rig.hpp"
#include "store/library.hpp"

namespace pbi::testing {
namespace {

// deploy/scenarios/scenario2.yaml: the corners the hands point at.
constexpr double kXmin = 2.1, kXmax = 3.7, kYmin = 0.0, kYmax = 0.68;
// deploy/worlds/lab.world: 7 g of 0.2 g pellets per box edge = 35 along the lower edge of
// the box at x 2.5..3.3, y 0.8..1.6, 0.197 m out (y 0.603, x 2.303..3.497): all inside the
// area and under the upper stripe's nozzle (0.4 m wide, centred 0.2 m below the top).
constexpr int kEdgePellets = 35;

// The world file's pellets inside [xmin, xmax] x [ymin, ymax] grown by `margin`.
int pellets_in(const robot::World& world, double xmin, double ymin, double xmax, double ymax, double margin)
{
    int n = 0;
    for (const auto& p : world.pellets) {
        n += p.x >= xmin - margin && p.x <= xmax + margin && p.y >= ymin - margin && p.y <= ymax + margin;
    }
    return n;
}

TEST(Scenario2, TeachVacuumAreaCoverageThenExecuteStopAndContinue)
{
    ServiceRig rig("scenario2");
    const auto library = e2e::scenario_library(rig);
    e2e::TruthObserver truth(rig.bus());
    e2e::DecisionObserver arbiter(rig.bus());

    const e2e::LaunchRun run = e2e::run_scenario(rig, {.arbiter = "--config deploy/arbiter.yaml --log-level debug",
                                                       .user = "--config deploy/user.yaml --scenario deploy/scenarios/scenario2.yaml"});
    ASSERT_EQ(run.code, std::optional<int>(0)) << "pbi up (pbi-user's exit ends it):\n" << run.steps << run.tail();
    ASSERT_TRUE(run.done) << run.steps;

    // The stored program: Vacuum(on), AreaCoverage(p0, p1) at the pointed corners.
    const auto programs = store::ProgramLibrary::read(library);
    ASSERT_EQ(programs.count("two"), 1u) << "no program 'two' in " << library;
    const msg::Program& two = programs.at("two");
    ASSERT_EQ(two.primitives().size(), 2u);
    const auto& vacuum = two.primitives()[0];
    EXPECT_EQ(vacuum.primitive(), "Vacuum");
    ASSERT_EQ(vacuum.parameters().size(), 1u);
    EXPECT_EQ(vacuum.parameters()[0].word(), "on");
    const auto& cover = two.primitives()[1];
    EXPECT_EQ(cover.primitive(), "AreaCoverage");
    ASSERT_EQ(cover.parameters().size(), 2u);
    ASSERT_EQ(cover.parameters()[0].points().size(), 1u);
    ASSERT_EQ(cover.parameters()[1].points().size(), 1u);
    const auto& p0 = cover.parameters()[0].points()[0];
    const auto& p1 = cover.parameters()[1].points()[0];
    const double xmin = std::min(p0.x(), p1.x()), xmax = std::max(p0.x(), p1.x());
    const double ymin = std::min(p0.y(), p1.y()), ymax = std::max(p0.y(), p1.y());
    EXPECT_NEAR(xmin, kXmin, 0.25);
    EXPECT_NEAR(xmax, kXmax, 0.25);
    EXPECT_NEAR(ymin, kYmin, 0.25);
    EXPECT_NEAR(ymax, kYmax, 0.25);

    // The decisions: the program runs, Stop overrides it, the program run again completes.
    const auto decisions = arbiter.decisions("cye");
    const std::string trace = e2e::DecisionObserver::trace(decisions);
    std::string stopped_request, continued_request;
    bool completed = false;
    for (std::size_t i = 1; i < decisions.size(); ++i) {
        const auto& d = decisions[i];
        const auto& before = decisions[i - 1];
        if (stopped_request.empty() && d.last_outcome() == msg::ARBITRATION_OVERRIDE &&
            d.last_reason().find("rule stop:") != std::string::npos && !before.running().empty() &&
            before.running()[0].program_name() == "two") {
            stopped_request = before.running()[0].request_id();
            EXPECT_TRUE(d.suspended().empty() && d.queued().empty()) << "Stop drops everything\n" << trace;
        }
        if (!stopped_request.empty() && continued_request.empty() && !d.running().empty() &&
            d.running()[0].program_name() == "two" && d.running()[0].request_id() != stopped_request) {
            continued_request = d.running()[0].request_id();
        }
        if (!continued_request.empty() && d.last_request_id() == continued_request &&
            d.last_outcome() == msg::ARBITRATION_COMPLETE) {
            completed = true;
        }
    }
    EXPECT_FALSE(stopped_request.empty()) << "no Stop overrode program two\n" << trace;
    EXPECT_FALSE(continued_request.empty()) << "program two did not run again after the stop\n" << trace;
    EXPECT_TRUE(completed) << "the continued program two did not complete\n" << trace;

    // The pellets, as the simulation counts them: none at first, taken one by one during
    // the sweep, each where the robot truly was in the area (the nozzle reaches 0.2 m to
    // the side, plus the pellets' own spread and the robot's radius along the stripe).
    const auto samples = truth.samples("cye");
    ASSERT_FALSE(samples.empty()) << "no pbi/sim/truth from the simulated robot";
    EXPECT_EQ(samples.front().truth.pellets_collected(), 0u);
    unsigned increments = 0;
    for (std::size_t i = 1; i < samples.size(); ++i) {
        const auto& a = samples[i - 1].truth;
        const auto& b = samples[i].truth;
        ASSERT_GE(b.pellets_collected(), a.pellets_collected());
        EXPECT_EQ(a.pellets_collected() + a.pellets_left(), b.pellets_collected() + b.pellets_left());
        if (b.pellets_collected() > a.pellets_collected()) {
            ++increments;
            EXPECT_TRUE(b.vacuum_on());
            EXPECT_TRUE(b.pose().x() > xmin - 0.35 && b.pose().x() < xmax + 0.35 && b.pose().y() > ymin - 0.35 &&
                        b.pose().y() < ymax + 0.35)
                << "a pellet taken at " << b.pose().x() << ", " << b.pose().y() << ", outside the area";
        }
    }
    const msg::SimTruth end = samples.back().truth;
    EXPECT_GE(end.pellets_collected(), static_cast<unsigned>(kEdgePellets * 3 / 4))
        << "the sweep should take up most of the " << kEdgePellets << " pellets along the box's edge";
    // Counted on the world file: the stripes sweep the whole area, so every pellet in it
    // (bar a few where the robot turns), and none farther than the nozzle's half width and
    // the turns reach (0.3 m) outside it.
    const auto world = robot::load_world(ServiceRig::deploy("worlds/lab.world"));
    ASSERT_TRUE(world);
    const int inside = pellets_in(*world, xmin, ymin, xmax, ymax, 0.0);
    const int reach = pellets_in(*world, xmin, ymin, xmax, ymax, 0.3);
    EXPECT_GE(static_cast<int>(end.pellets_collected()), inside - 3) << inside << " pellets lie in the area";
    EXPECT_LE(static_cast<int>(end.pellets_collected()), reach) << reach << " pellets lie within 0.3 m of the area";
    EXPECT_EQ(end.pellets_collected() + end.pellets_left(), world->pellets.size());
    EXPECT_GE(increments, 5u) << "the pellets should be taken up along the sweep, not at once";
    EXPECT_NEAR(end.collected_mass(), end.pellets_collected() * 0.0002, 1e-9);
    EXPECT_TRUE(end.vacuum_on());

    // Where the robot truly is: at an end of the last stripe, inside the area; and its
    // odometry agrees with the truth.
    const auto last = truth.last("cye");
    const auto believed = arbiter.state("cye");
    ASSERT_TRUE(last && believed);
    const double x = last->pose().x(), y = last->pose().y();
    EXPECT_TRUE(x > xmin - 0.3 && x < xmax + 0.3 && y > ymin - 0.3 && y < ymax + 0.3)
        << "the robot truly ended at " << x << ", " << y;
    EXPECT_LT(std::min(std::abs(x - xmin), std::abs(x - xmax)), 0.35) << "not at a stripe's end: " << x << ", " << y;
    EXPECT_LT(std::hypot(x - believed->pose().x(), y - believed->pose().y()), 0.3)
        << "odometry drifted from the truth by more than 0.3 m";
    std::printf("scenario2: area %.2f %.2f .. %.2f %.2f (%d pellets in it, %d within 0.3 m); %u pellets taken (%u "
                "steps), %u left; robot truly at %.3f %.3f, believes %.3f %.3f\n",
                xmin, ymin, xmax, ymax, inside, reach, end.pellets_collected(), increments, end.pellets_left(), x, y,
                believed->pose().x(), believed->pose().y());
}

}  // namespace
}  // namespace pbi::testing
