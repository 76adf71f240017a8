// The "arm" executor: Goto by IK and a joint trajectory (limits held at every tick),
// refusals with the reason, the Cartesian jog, the gripper picking up, carrying and
// putting down an object, Stop, the state it reports, and its config and world file.
#include <cmath>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "robot/arm_executor.hpp"
#include "test_util.hpp"

namespace pbi::robot {
namespace {

using namespace test;  // the helpers of every robot test (test_util.hpp)

TableWorld table()
{
    auto w = parse_table_world("table -0.4 -1.6 1.8 1.6\nobject cup 1.2 0.6\nobject block 0.9 -0.8\n", "test.world");
    EXPECT_TRUE(w) << w.error().message();
    return *w;
}

ArmParams params()
{
    ArmParams p;
    p.home = {0, 1.8, 1.2};
    p.max_joint_velocity = 1.2;
    p.max_joint_acceleration = 3.0;
    p.grasp_radius = 0.1;
    return p;
}

// Runs `c` to its end at 50 Hz, checking the joint limits and the joint velocity limit
// at every tick.
StatusUpdate run_checked(ArmExecutor& ex, const std::string& id, const msg::PrimitiveCall& c, double* peak = nullptr)
{
    auto u = test::last_of(ex.submit(id, c), id);
    double t = 0, top = 0;
    Joints prev = ex.joints();
    while (u && !test::terminal(u->state) && t < 120) {
        if (auto n = test::last_of(ex.step(0.02), id)) u = n;
        t += 0.02;
        EXPECT_TRUE(ex.params().geometry.within_limits(ex.joints()));
        for (std::size_t i = 0; i < 3; ++i) {
            top = std::max(top, std::abs(ex.joints()[i] - prev[i]) / 0.02);
        }
        prev = ex.joints();
    }
    if (peak) *peak = top;
    return u ? *u : StatusUpdate{};
}

TEST(ArmExecutor, AdvertisesTypedPrimitives)
{
    ArmExecutor ex(table(), params());
    EXPECT_EQ(ex.kind(), "arm");
    std::vector<std::string> names;
    for (const auto& s : ex.primitives()) names.push_back(s.name());
    EXPECT_EQ(names, (std::vector<std::string>{"Goto", "GoHome", "Move", "Grasp", "Stop"}));
    const auto& grasp = ex.primitives()[3].parameters()[0];
    EXPECT_EQ(grasp.kind(), msg::PARAMETER_WORD);
    EXPECT_EQ(grasp.words(), (std::vector<std::string>{"open", "close"}));
    EXPECT_EQ(ex.primitives()[0].parameters()[0].kind(), msg::PARAMETER_POINT);
}

TEST(ArmExecutor, GotoReachesThePointWithinTheJointLimits)
{
    ArmExecutor ex(table(), params());
    double peak = 0;
    const auto u = run_checked(ex, "g1", call("Goto", {point("position", 1.1, -0.4)}), &peak);
    ASSERT_EQ(u.state, msg::PRIMITIVE_SUCCEEDED) << u.message;
    EXPECT_NEAR(ex.tool().x, 1.1, 1e-6);
    EXPECT_NEAR(ex.tool().y, -0.4, 1e-6);
    EXPECT_LE(peak, 1.2 * 1.001);
    EXPECT_GT(peak, 0.5);
    EXPECT_FALSE(ex.active());
    // The state: the tool as the pose, three joints and the gripper.
    msg::RobotState s;
    ex.fill_state(s);
    EXPECT_NEAR(s.pose().x(), 1.1, 1e-6);
    EXPECT_NEAR(s.pose().y(), -0.4, 1e-6);
    ASSERT_EQ(s.joint_positions().size(), 4u);
    EXPECT_NEAR(s.joint_positions()[3], 0.08, 1e-12);  // open
    EXPECT_NEAR(s.tool_pose().position().x(), 1.1, 1e-6);
    EXPECT_NEAR(s.tool_pose().qw() * s.tool_pose().qw() + s.tool_pose().qz() * s.tool_pose().qz(), 1, 1e-12);
    EXPECT_TRUE(s.active_primitive().empty());
    msg::SimTruth truth;
    ASSERT_TRUE(ex.fill_truth(truth));
    EXPECT_NEAR(truth.pose().x(), 1.1, 1e-6);
    EXPECT_NEAR(truth.pose().y(), -0.4, 1e-6);
}

TEST(ArmExecutor, RefusesUnreachableAndOffTableTargetsWithoutMoving)
{
    ArmExecutor ex(table(), params());
    const Joints before = ex.joints();
    // On the table but 1.79 m from the shoulder (reach 1.65 m).
    auto u = test::last_of(ex.submit("far", call("Goto", {point("position", 1.7, 0.7)})), "far");
    ASSERT_TRUE(u);
    EXPECT_EQ(u->state, msg::PRIMITIVE_REJECTED);
    EXPECT_NE(u->message.find("reaches at most 1.65 m"), std::string::npos) << u->message;
    u = test::last_of(ex.submit("off", call("Goto", {point("position", -0.6, 0.0)})), "off");
    EXPECT_EQ(u->state, msg::PRIMITIVE_REJECTED);
    EXPECT_NE(u->message.find("off the table"), std::string::npos) << u->message;
    u = test::last_of(ex.submit("vac", call("Vacuum", {word("state", "on")})), "vac");
    EXPECT_EQ(u->state, msg::PRIMITIVE_REJECTED);
    EXPECT_NE(u->message.find("unknown primitive 'Vacuum'"), std::string::npos) << u->message;
    EXPECT_NE(u->message.find("(arm) runs Goto, GoHome, Move, Grasp, Stop"), std::string::npos) << u->message;
    u = test::last_of(ex.submit("w", call("Grasp", {word("state", "squeeze")})), "w");
    EXPECT_EQ(u->state, msg::PRIMITIVE_REJECTED);
    ex.step(0.1);
    EXPECT_EQ(ex.joints(), before);
    EXPECT_FALSE(ex.active());
}

TEST(ArmExecutor, PicksUpCarriesAndPutsDownAnObject)
{
    ArmExecutor ex(table(), params());
    ASSERT_EQ(run_checked(ex, "1", call("Goto", {point("position", 1.2, 0.6)})).state, msg::PRIMITIVE_SUCCEEDED);
    auto u = run_checked(ex, "2", call("Grasp", {word("state", "close")}));
    ASSERT_EQ(u.state, msg::PRIMITIVE_SUCCEEDED) << u.message;
    EXPECT_NE(u.message.find("grasped cup"), std::string::npos) << u.message;
    ASSERT_TRUE(ex.held());
    EXPECT_EQ(ex.held()->id, "cup");
    EXPECT_LT(ex.gripper(), 0.08);
    // Carried along the trajectory: it is where the tool is at every tick.
    ex.submit("3", call("Goto", {point("position", 0.5, -1.0)}));
    for (int i = 0; i < 400 && ex.active(); ++i) {
        ex.step(0.02);
        EXPECT_NEAR(distance(ex.objects()[0].position, ex.tool().position()), 0, 1e-12);
    }
    u = run_checked(ex, "4", call("Grasp", {word("state", "open")}));
    ASSERT_EQ(u.state, msg::PRIMITIVE_SUCCEEDED) << u.message;
    EXPECT_NE(u.message.find("released cup at (0.5, -1)"), std::string::npos) << u.message;
    EXPECT_FALSE(ex.held());
    // The arm goes home; the cup stays put, the block never moved.
    ASSERT_EQ(run_checked(ex, "5", call("GoHome")).state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_NEAR(ex.objects()[0].position.x, 0.5, 1e-6);
    EXPECT_NEAR(ex.objects()[0].position.y, -1.0, 1e-6);
    EXPECT_EQ(ex.objects()[1].position, (Vec2{0.9, -0.8}));
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(ex.joints()[i], ex.params().home[i], 1e-9);
}

TEST(ArmExecutor, GraspingNothingFailsAndSaysWhatIsNear)
{
    ArmExecutor ex(table(), params());
    ASSERT_EQ(run_checked(ex, "1", call("Goto", {point("position", 1.0, 0.2)})).state, msg::PRIMITIVE_SUCCEEDED);
    const auto u = run_checked(ex, "2", call("Grasp", {word("state", "close")}));
    EXPECT_EQ(u.state, msg::PRIMITIVE_FAILED);
    EXPECT_NE(u.message.find("nothing to grasp within 0.1 m"), std::string::npos) << u.message;
    EXPECT_NE(u.message.find("the nearest object, cup"), std::string::npos) << u.message;
    EXPECT_FALSE(ex.held());
}

TEST(ArmExecutor, MoveJogsTheToolInAStraightLineHoldingItsAngle)
{
    ArmExecutor ex(table(), params());
    ASSERT_EQ(run_checked(ex, "1", call("Goto", {point("position", 0.9, 0.3)})).state, msg::PRIMITIVE_SUCCEEDED);
    const Pose start = ex.tool();
    // 0.1 m/s for 2 s, to the tool's left.
    const auto u = run_checked(ex, "2",
                               call("Move", {scalar("velocity", 0.1), scalar("angle", std::numbers::pi / 2), scalar("duration", 2)}));
    ASSERT_EQ(u.state, msg::PRIMITIVE_SUCCEEDED) << u.message;
    const Pose end = ex.tool();
    const Vec2 left{-std::sin(start.theta), std::cos(start.theta)};
    EXPECT_NEAR((end.position() - start.position()).dot(left), 0.2, 2e-3);
    EXPECT_NEAR(distance(end.position(), start.position() + left * 0.2), 0, 3e-3);
    EXPECT_NEAR(wrap_angle(end.theta - start.theta), 0, 2e-3);
}

TEST(ArmExecutor, MoveStopsAtTheTableEdgeAndStopPreempts)
{
    ArmExecutor ex(table(), params());
    ASSERT_EQ(run_checked(ex, "1", call("Goto", {point("position", 0.2, -1.1)})).state, msg::PRIMITIVE_SUCCEEDED);
    // Towards -y at 0.3 m/s for 10 s: the table ends at y = -1.6.
    const Pose t = ex.tool();
    const double angle = wrap_angle(-std::numbers::pi / 2 - t.theta);
    auto u = run_checked(ex, "2", call("Move", {scalar("velocity", 0.3), scalar("angle", angle), scalar("duration", 10)}));
    EXPECT_EQ(u.state, msg::PRIMITIVE_FAILED);
    EXPECT_NE(u.message.find("the tool reached the table's edge at"), std::string::npos) << u.message;
    EXPECT_GE(ex.tool().y, -1.6);
    EXPECT_LT(ex.tool().y, -1.6 + 0.3 * 0.02 + 1e-3);  // within one tick of the edge
    EXPECT_NEAR(ex.tool().x, 0.2, 2e-3);
    // A Goto interrupted by Stop: PREEMPTED at once; each joint then brakes to rest at the
    // acceleration limit, coasting qd^2 / (2 a), and nothing moves afterwards.
    ex.submit("3", call("Goto", {point("position", 0.6, 0.9)}));
    for (int i = 0; i < 20; ++i) ex.step(0.02);
    const Joints qd = ex.joint_velocities();
    ASSERT_GT(std::abs(qd[0]) + std::abs(qd[1]) + std::abs(qd[2]), 0.1);
    const auto stop = ex.submit("4", call("Stop"));
    auto g = test::last_of(stop, "3");
    ASSERT_TRUE(g);
    EXPECT_EQ(g->state, msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(test::last_of(stop, "4")->state, msg::PRIMITIVE_SUCCEEDED);
    const Joints q0 = ex.joints();
    const double a = params().max_joint_acceleration;
    int steps = 0;
    while (ex.active() && steps < 100) {
        ex.step(0.02);
        ++steps;
    }
    EXPECT_FALSE(ex.active());
    const double fastest = std::max({std::abs(qd[0]), std::abs(qd[1]), std::abs(qd[2])});
    EXPECT_NEAR(steps * 0.02, fastest / a, 0.02 + 1e-9);  // the fastest joint's ramp ends last
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(ex.joints()[i] - q0[i], qd[i] * std::abs(qd[i]) / (2 * a), std::abs(qd[i]) * 0.02 + 1e-9) << "joint " << i;
    }
    const Joints q = ex.joints();
    ex.step(0.02);
    EXPECT_EQ(ex.joints(), q);
}

TEST(ArmExecutor, MoveStopsAtAJointLimit)
{
    ArmParams p = params();
    p.geometry.min = {-0.6, -2.6, -2.6};  // the shoulder turns only in [-0.6, -0.1] rad
    p.geometry.max = {-0.1, 2.6, 2.6};
    p.home = {-0.3, 1.0, 1.0};
    ArmExecutor ex(table(), p);
    // Nearly stretched out, the tool radial: the wrist 1.6125 - 0.25 m out along bearing
    // -0.1244, cos q2 = (1.3625^2 - 0.8^2 - 0.6^2) / (2 0.8 0.6) = 0.892, q2 = 0.469,
    // q1 = -0.1244 - atan2(0.6 sin q2, 0.8 + 0.6 cos q2) = -0.325 rad.
    ASSERT_EQ(run_checked(ex, "1", call("Goto", {point("position", 1.6, -0.2)})).state, msg::PRIMITIVE_SUCCEEDED);
    EXPECT_NEAR(ex.joints()[0], -0.325, 0.002);
    EXPECT_NEAR(ex.joints()[1], 0.469, 0.002);
    // Sweeping the tool to the left (world +y) turns the shoulder counter-clockwise.
    const double angle = wrap_angle(std::numbers::pi / 2 - ex.tool().theta);
    const auto u = run_checked(ex, "2", call("Move", {scalar("velocity", 0.2), scalar("angle", angle), scalar("duration", 20)}));
    EXPECT_EQ(u.state, msg::PRIMITIVE_FAILED);
    EXPECT_NE(u.message.find("joint 1 reached its limit -0.1 rad"), std::string::npos) << u.message;
    EXPECT_TRUE(ex.params().geometry.within_limits(ex.joints()));
    EXPECT_NEAR(ex.joints()[0], -0.1, 0.01);
    EXPECT_GT(ex.tool().y, 0.0);
}

TEST(ArmExecutor, ANewGotoPreemptsTheRunningOne)
{
    ArmExecutor ex(table(), params());
    ex.submit("1", call("Goto", {point("position", 1.2, 0.6)}));
    for (int i = 0; i < 10; ++i) ex.step(0.02);
    const auto out = ex.submit("2", call("Goto", {point("position", 0.9, -0.8)}));
    EXPECT_EQ(test::last_of(out, "1")->state, msg::PRIMITIVE_PREEMPTED);
    EXPECT_EQ(test::last_of(out, "2")->state, msg::PRIMITIVE_ACCEPTED);
    EXPECT_EQ(ex.planned_path().command_id, "2");
    EXPECT_EQ(ex.planned_path().waypoints.size(), 21u);
    // The planned path ends at the target.
    EXPECT_NEAR(distance(ex.planned_path().waypoints.back(), {0.9, -0.8}), 0, 1e-9);
}

TEST(ArmWorld, BadLinesNameTheFileAndLine)
{
    auto w = parse_table_world("table 0 0 1 1\nobject cup 2 0.5\n", "t.world");
    ASSERT_FALSE(w);
    EXPECT_NE(w.error().message().find("t.world: object 'cup' at (2, 0.5) is off the table"), std::string::npos)
        << w.error().message();
    w = parse_table_world("# x\ntable 0 0 1 1\nobject cup 0.5 zero\n", "t.world");
    ASSERT_FALSE(w);
    EXPECT_NE(w.error().message().find("t.world:3: 'zero' is not a number"), std::string::npos) << w.error().message();
    w = parse_table_world("table 0 0 1 1\nlamp 1 2\n", "t.world");
    EXPECT_NE(w.error().message().find("t.world:2: unknown line 'lamp'"), std::string::npos) << w.error().message();
    w = parse_table_world("object cup 0 0\n", "t.world");
    EXPECT_NE(w.error().message().find("no table line"), std::string::npos) << w.error().message();
}

TEST(ArmConfig, TheShippedConfigBuildsTheArm)
{
    const std::string dir = std::string(PBI_SOURCE_DIR) + "/deploy";
    app::ConfigFile file(dir + "/arm.yaml");
    std::string kind;
    file.read("kind", kind);
    ASSERT_EQ(kind, "arm");
    auto ex = make_executor(kind, file, dir);
    ASSERT_TRUE(ex);
    EXPECT_EQ(ex->kind(), "arm");
    auto* arm = dynamic_cast<ArmExecutor*>(ex.get());
    ASSERT_TRUE(arm);
    EXPECT_EQ(arm->objects().size(), 2u);
    EXPECT_NEAR(arm->params().geometry.reach(), 1.65, 1e-12);
}

TEST(ArmConfig, BadSettingsNameTheKey)
{
    const std::string path = ::testing::TempDir() + "arm-bad.yaml";
    std::ofstream(path) << "kind: arm\nworld: " << PBI_SOURCE_DIR << "/deploy/worlds/table.world\nlinks: [0.5, 0.5]\n";
    app::ConfigFile file(path);
    const std::string links = executor_error("arm", file, ::testing::TempDir());
    EXPECT_NE(links.find(":3: key 'links'"), std::string::npos) << "two links: " << links;
    std::ofstream(path) << "kind: arm\nworld: " << PBI_SOURCE_DIR << "/deploy/worlds/table.world\nhome: [3.0, 0, 0]\n";
    app::ConfigFile file2(path);
    const std::string home = executor_error("arm", file2, ::testing::TempDir());
    EXPECT_NE(home.find("outside the joint limits"), std::string::npos) << "a home outside the limits: " << home;
}

}  // namespace
}  // namespace pbi::robot
