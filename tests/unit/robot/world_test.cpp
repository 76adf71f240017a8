#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "robot/world.hpp"

namespace pbi::robot {
namespace {

TEST(World, ParsesRoomBoxesAndPellets)
{
    auto w = parse_world("# a comment\nroom -1 -2 5 2   # walls\nbox 1 0.5 2 1.5\n\npellet 3 -1\n", "t.world");
    ASSERT_TRUE(w.ok()) << w.error().message();
    EXPECT_EQ(w->room.min, (Vec2{-1, -2}));
    EXPECT_EQ(w->room.max, (Vec2{5, 2}));
    ASSERT_EQ(w->obstacles.size(), 1u);
    ASSERT_EQ(w->pellets.size(), 1u);
    EXPECT_TRUE(w->occupied({1.5, 1.0}));
    EXPECT_FALSE(w->occupied({0, 0}));
    // Clearance by hand: from (0, 0) the nearest wall is the left one, 1 m away.
    EXPECT_DOUBLE_EQ(w->clearance({0, 0}), 1.0);
    // From (1.5, 0) the box is 0.5 m up.
    EXPECT_DOUBLE_EQ(w->clearance({1.5, 0}), 0.5);
    EXPECT_TRUE(w->collides({1.5, 0.2}, 0.31));
    EXPECT_FALSE(w->collides({1.5, 0.2}, 0.29));
}

// Appendix A: 7 g per edge of every obstacle, 0.2 g a pellet; two boxes, 56 g.
TEST(World, PelletsAroundBoxesFollowAppendixA)
{
    auto w = parse_world("room -1 -3 7 3\nbox 2 0.5 3 1.5\nbox 4 -1.5 5 -0.5\npellets_around_boxes 7 0.197\n", "a.world");
    ASSERT_TRUE(w.ok()) << w.error().message();
    EXPECT_EQ(w->pellets.size(), 2u * 4u * 35u);
    EXPECT_NEAR(static_cast<double>(w->pellets.size()) * kPelletMassKg, 0.056, 1e-12);
    for (const Vec2& p : w->pellets) {
        const double d = std::min(w->obstacles[0].distance_to(p), w->obstacles[1].distance_to(p));
        EXPECT_GE(d, 0.197 - 1e-9);
        EXPECT_LE(d, 0.197 * std::sqrt(2.0) + 1e-9);
    }
}

struct BadCase {
    const char* text;
    const char* message;
};

class WorldErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(WorldErrors, NameTheLineAndTheValue)
{
    auto w = parse_world(GetParam().text, "lab.world");
    ASSERT_FALSE(w.ok());
    EXPECT_EQ(w.error().message(), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, WorldErrors,
    ::testing::Values(
        BadCase{"room -1 -1 5 5\nbox 1 1 2\n", "lab.world:2: 'box' takes 4 numbers (XMIN YMIN XMAX YMAX), got 3"},
        BadCase{"room -1 -1 5 5\nbox 1 1 two 2\n", "lab.world:2: 'box': expected a finite number, got \"two\""},
        BadCase{"room -1 -1 5 5\nbox 1 1 nan 2\n", "lab.world:2: 'box': expected a finite number, got \"nan\""},
        BadCase{"room -1 -1 5 5\n\nwall 1 1 2 2\n",
                "lab.world:3: unknown keyword 'wall'; expected room, box, pellet or pellets_around_boxes"},
        BadCase{"room 1 1 5 5\n", "lab.world:1: 'room' must contain home (0, 0), the world origin"},
        BadCase{"room -1 -1 5 5\nroom -1 -1 5 5\n", "lab.world:2: a second 'room': a world has exactly one"},
        BadCase{"box 1 1 2 2\n", "lab.world: no 'room XMIN YMIN XMAX YMAX' line; a world needs one"},
        BadCase{"room -1 -1 5 5\nbox 2 1 1 2\n", "lab.world:2: 'box': XMIN < XMAX and YMIN < YMAX needed, got 2 1 1 2"},
        BadCase{"room -1 -1 5 5\nbox 4 4 6 6\n", "lab.world:2: 'box' lies (partly) outside the room"},
        BadCase{"room -1 -1 5 5\nbox -0.5 -0.5 0.5 0.5\n",
                "lab.world:2: 'box' covers home (0, 0), where the robot starts and docks"},
        BadCase{"room -1 -1 5 5\nbox 1 1 2 2\npellet 1.5 1.5\n",
                "lab.world:3: 'pellet' at (1.5, 1.5) is inside an obstacle or outside the room"}));

TEST(World, UnreadableFileIsNamed)
{
    auto w = load_world("/nonexistent/lab.world");
    ASSERT_FALSE(w.ok());
    EXPECT_EQ(w.error().message(), "/nonexistent/lab.world: cannot read the world file");
}

TEST(World, TheShippedLabWorldLoads)
{
    auto w = load_world(std::string(PBI_SOURCE_DIR) + "/deploy/worlds/lab.world");
    ASSERT_TRUE(w.ok()) << w.error().message();
    EXPECT_EQ(w->obstacles.size(), 2u);
    EXPECT_NEAR(static_cast<double>(w->pellets.size()) * kPelletMassKg, 0.056, 1e-12);
}

TEST(World, RandomWorldsKeepTheirGaps)
{
    for (uint64_t seed = 0; seed < 20; ++seed) {
        const World w = random_world(seed, {.boxes = 5, .gap = 0.6});
        EXPECT_EQ(w.obstacles.size(), 5u) << seed;
        EXPECT_GE(w.clearance({0, 0}), 0.5);
        for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
            for (std::size_t j = i + 1; j < w.obstacles.size(); ++j) {
                const Box& a = w.obstacles[i];
                const Box& b = w.obstacles[j];
                const double gx = std::max(b.min.x - a.max.x, a.min.x - b.max.x);
                const double gy = std::max(b.min.y - a.max.y, a.min.y - b.max.y);
                EXPECT_GT(std::max(gx, gy), 0.6) << seed;
            }
        }
    }
    EXPECT_EQ(random_world(7).obstacles[0].min, random_world(7).obstacles[0].min);  // seeded
}

}  // namespace
}  // namespace pbi::robot
