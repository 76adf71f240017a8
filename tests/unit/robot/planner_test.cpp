#include <gtest/gtest.h>

#include <cmath>

#include "robot/planner.hpp"

namespace pbi::robot {
namespace {

GridSpec spec() { return {.resolution = 0.05, .origin = {-1, -1}, .width = 100, .height = 60}; }

double length(Vec2 start, const std::vector<Vec2>& path)
{
    double l = 0;
    for (const Vec2& p : path) {
        l += distance(start, p);
        start = p;
    }
    return l;
}

TEST(GridMap, CellsAndEvidence)
{
    ProbabilityGrid m(spec());
    EXPECT_EQ(m.cell({-1, -1}), (Cell{0, 0}));
    EXPECT_EQ(m.cell({0.0, 0.0}), (Cell{20, 20}));
    EXPECT_NEAR(m.center({20, 20}).x, 0.025, 1e-12);
    EXPECT_DOUBLE_EQ(m.probability(Vec2{0, 0}), 0.5);
    m.observe_free({0, 0}, 0.1);
    // One free observation: log-odds -0.4, p = 1 / (1 + e^0.4).
    EXPECT_NEAR(m.probability(Vec2{0.01, 0.01}), 1 / (1 + std::exp(0.4)), 1e-6);
    EXPECT_FALSE(m.known(m.cell({0.3, 0})));
    for (int i = 0; i < 20; ++i) {
        m.observe_free({0, 0}, 0.1);
    }
    m.observe_occupied({0.01, 0.01});  // a bump outweighs the free passes
    EXPECT_NEAR(m.probability(Vec2{0.01, 0.01}), 1 / (1 + std::exp(-2.0)), 1e-6);
    const auto p = m.probabilities();
    ASSERT_EQ(p.size(), 6000u);
    EXPECT_FLOAT_EQ(p[m.index({20, 20})], static_cast<float>(1 / (1 + std::exp(-2.0))));
}

TEST(Planner, AnEmptyMapGivesTheStraightLine)
{
    ProbabilityGrid m(spec());
    auto path = plan_path(m, {0, 0}, {3, 1}, {});
    ASSERT_TRUE(path.ok()) << path.error().message();
    ASSERT_EQ(path->size(), 1u);
    EXPECT_EQ(path->back(), (Vec2{3, 1}));
}

// A wall of bumps across x = 1.5 from y = -1 to y = 1.2 (the map's bottom edge up):
// the path must go round its top end, clear of it by the radius plus margin.
TEST(Planner, GoesAroundAKnownWall)
{
    ProbabilityGrid m(spec());
    for (double y = -1; y <= 1.2; y += 0.05) {
        m.observe_occupied({1.52, y});
    }
    PlannerParams pp;
    auto path = plan_path(m, {0, 0}, {3, 0}, pp);
    ASSERT_TRUE(path.ok()) << path.error().message();
    const CostMap cost(m, pp);
    Vec2 prev{0, 0};
    bool above = false;
    for (const Vec2& p : *path) {
        EXPECT_TRUE(cost.line_free(prev, p));
        above = above || p.y > 1.2 + pp.robot_radius;
        prev = p;
    }
    EXPECT_TRUE(above);
    // Lower bound by hand: via the corner (1.525, 1.475) (wall end + radius + margin),
    // sqrt(1.525^2 + 1.475^2) + sqrt(1.475^2 + 1.475^2) = 2.12 + 2.09 = 4.21 m.
    const double l = length({0, 0}, *path);
    EXPECT_GT(l, 4.1);
    EXPECT_LT(l, 4.6);
}

TEST(Planner, RefusesWithReasons)
{
    ProbabilityGrid m(spec());
    // A closed ring of bumps around (3, 1).
    for (double a = 0; a < 2 * M_PI; a += 0.02) {
        m.observe_occupied({3 + 0.6 * std::cos(a), 1 + 0.6 * std::sin(a)});
    }
    auto inside = plan_path(m, {0, 0}, {3, 1}, {});
    ASSERT_FALSE(inside.ok());
    EXPECT_EQ(inside.error().message(), "no path from (0, 0) to (3, 1): the obstacles found so far wall it in");
    auto on = plan_path(m, {0, 0}, {3.6, 1}, {});
    ASSERT_FALSE(on.ok());
    EXPECT_EQ(on.error().message(), "goal (3.6, 1) is inside or within the robot's radius of an obstacle it has found");
    auto off = plan_path(m, {0, 0}, {30, 1}, {});
    ASSERT_FALSE(off.ok());
    EXPECT_EQ(off.error().message(), "goal (30, 1) is outside the robot's map");
}

TEST(Planner, AStartInsideTheGrownObstacleLeavesIt)
{
    ProbabilityGrid m(spec());
    m.observe_occupied({0.22, 0.0});  // just bumped, straight ahead
    auto path = plan_path(m, {0, 0}, {2, 0}, {});
    ASSERT_TRUE(path.ok()) << path.error().message();
    EXPECT_GE(path->size(), 2u);
    const CostMap cost(m, {});
    EXPECT_TRUE(cost.lethal(Vec2{0, 0}));
    EXPECT_FALSE(cost.lethal(path->front()));
}

}  // namespace
}  // namespace pbi::robot
