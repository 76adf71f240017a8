// changed_path: a RobotPath only when the executor's path revision changed, with its
// command id and every waypoint copied.
#include <gtest/gtest.h>

#include "robot_service/path.hpp"
#include "stub_executor.hpp"

namespace pbi::robot_service {
namespace {

TEST(ChangedPath, NothingWhileTheRevisionIsTheSame)
{
    testing::StubExecutor ex;
    uint64_t revision = 0;
    EXPECT_FALSE(changed_path(ex, "cye", revision, 1));
    ex.path.command_id = "c1";  // a new path, but the revision says nothing changed
    EXPECT_FALSE(changed_path(ex, "cye", revision, 2));
    EXPECT_EQ(revision, 0u);
}

TEST(ChangedPath, ANewRevisionGivesThePathWithItsWaypointsCopied)
{
    testing::StubExecutor ex;
    ex.path.command_id = "goto-7";
    ex.path.waypoints = {{1.0, 2.0}, {3.5, -4.25}};
    ex.revision = 3;
    uint64_t revision = 0;
    const std::optional<msg::RobotPath> p = changed_path(ex, "yellow", revision, 42);
    ASSERT_TRUE(p);
    EXPECT_EQ(revision, 3u);
    EXPECT_EQ(p->robot_id(), "yellow");
    EXPECT_EQ(p->stamp(), 42);
    EXPECT_EQ(p->command_id(), "goto-7");
    ASSERT_EQ(p->waypoints().size(), 2u);
    EXPECT_EQ(p->waypoints()[0].x(), 1.0);
    EXPECT_EQ(p->waypoints()[0].y(), 2.0);
    EXPECT_EQ(p->waypoints()[0].z(), 0.0);
    EXPECT_EQ(p->waypoints()[1].x(), 3.5);
    EXPECT_EQ(p->waypoints()[1].y(), -4.25);
    // Once taken, the same revision gives nothing.
    EXPECT_FALSE(changed_path(ex, "yellow", revision, 43));
}

TEST(ChangedPath, APathThatEndedIsAnEmptyPath)
{
    testing::StubExecutor ex;
    ex.path.command_id = "goto-7";
    ex.path.waypoints = {{1.0, 2.0}};
    ex.revision = 1;
    uint64_t revision = 0;
    ASSERT_TRUE(changed_path(ex, "cye", revision, 1));
    ex.path = {};
    ex.revision = 2;
    const std::optional<msg::RobotPath> p = changed_path(ex, "cye", revision, 2);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->command_id(), "");
    EXPECT_TRUE(p->waypoints().empty());
}

}  // namespace
}  // namespace pbi::robot_service
