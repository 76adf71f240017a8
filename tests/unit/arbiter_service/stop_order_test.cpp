// StopOrder: an execute request older than a Stop or cancel handled for its robot is
// overtaken; other robots, newer requests, Stops and programming control pass.
#include <gtest/gtest.h>

#include "arbiter_service/stop_order.hpp"
#include "messages.hpp"

namespace pbi::arbiter_service {
namespace {

msg::TaskRequest request(const std::string& robot, msg::TaskAction action, const std::string& task = "Goto")
{
    return pbi::testing::task_request("r", task).robot(robot).action(action);
}

msg::TaskRequest go(const std::string& robot) { return request(robot, msg::TASK_EXECUTE); }
msg::TaskRequest stop(const std::string& robot) { return request(robot, msg::TASK_EXECUTE, "Stop"); }

TEST(StopOrder, BeforeAnyStopEveryRequestPasses)
{
    StopOrder order;
    EXPECT_FALSE(order.overtaken(go("cye"), 1));
    EXPECT_TRUE(order.arrive(go("cye"), 1));
    EXPECT_TRUE(order.arrive(go("cye"), 0));
}

TEST(StopOrder, AnExecuteRequestOlderThanAHandledStopIsOvertaken)
{
    StopOrder order;
    ASSERT_TRUE(order.arrive(stop("cye"), 5));  // handled ahead of requests 3 and 4
    EXPECT_TRUE(order.overtaken(go("cye"), 3));
    EXPECT_FALSE(order.arrive(go("cye"), 3));
    EXPECT_FALSE(order.arrive(go("cye"), 4));
    EXPECT_FALSE(order.arrive(request("cye", msg::TASK_EXECUTE_PROGRAM, "one"), 4));
}

TEST(StopOrder, ANewerRequestAndOtherRobotsAreNotOvertaken)
{
    StopOrder order;
    ASSERT_TRUE(order.arrive(stop("cye"), 5));
    EXPECT_FALSE(order.overtaken(go("cye"), 5));  // the Stop itself
    EXPECT_TRUE(order.arrive(go("cye"), 6));
    EXPECT_FALSE(order.overtaken(go("arm"), 3));
    EXPECT_TRUE(order.arrive(go("arm"), 3));
}

TEST(StopOrder, ACancelCountsAsAStopAndTheNewestOneHolds)
{
    StopOrder order;
    ASSERT_TRUE(order.arrive(request("cye", msg::TASK_CANCEL), 8));
    EXPECT_FALSE(order.arrive(go("cye"), 7));
    // An older Stop handled after it passes (it drops every task) and does not move the
    // line back: request 7 stays overtaken.
    EXPECT_TRUE(order.arrive(stop("cye"), 2));
    EXPECT_FALSE(order.arrive(go("cye"), 7));
    EXPECT_TRUE(order.arrive(go("cye"), 9));
}

TEST(StopOrder, ProgrammingControlIsNeverOvertaken)
{
    StopOrder order;
    ASSERT_TRUE(order.arrive(stop("cye"), 5));
    EXPECT_TRUE(order.arrive(request("cye", msg::TASK_START_PROGRAMMING, ""), 3));
    EXPECT_TRUE(order.arrive(request("cye", msg::TASK_FINISH_PROGRAMMING, ""), 4));
}

}  // namespace
}  // namespace pbi::arbiter_service
