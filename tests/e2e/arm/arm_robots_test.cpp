// Two robots of different kinds under one pbi-arbiter, each its own pbi-robot
// process: the simulated Cye (kind mobile-vacuum, id "cye") and the simulated arm (kind
// arm, id "arm"). Each moves when addressed and only then; a primitive or a program the
// addressed robot lacks is refused with the reason on pbi/task/status (by the arbiter, or
// by the arm, which the arbiter reports when the task ends); a pick-and-place
// program runs on the arm, its Grasp statuses saying what was picked up and where it
// was put down.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "messages.hpp"
#include "robot_watch.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;

msg::PrimitiveCall go(double x, double y) { return msg::primitive_call("Goto", {msg::point_parameter("position", x, y)}); }
msg::PrimitiveCall grasp(const std::string& state)
{
    return msg::primitive_call("Grasp", {msg::word_parameter("state", state)});
}

class ArmRobots : public ::testing::Test {
protected:
    void SetUp() override
    {
        rig_.start("pbi-arbiter", {"--config", rig_.write("arbiter.yaml", "policy: " + ServiceRig::deploy("arbitration-policy.yaml") +
                                                                             "\nheartbeat_period: 0.1\nlog_level: warn\n")});
        rig_.start("pbi-robot", {"--config", rig_.write("cye.yaml", "world: " + ServiceRig::deploy("worlds/lab.world") +
                                                                        "\ntime_scale: 4\nlog_level: warn\n"),
                                 "--robot-id", "cye"});
        rig_.start("pbi-robot", {"--config", rig_.write("arm.yaml", "kind: arm\nworld: " + ServiceRig::deploy("worlds/table.world") +
                                                                        "\ntime_scale: 4\nlog_level: warn\n"
                                                                        "links: [0.8, 0.6, 0.25]\nhome: [0.0, 1.8, 1.2]\n"),
                                 "--robot-id", "arm"});
        // Ready when the arbiter knows both robots (a status for each) and hears us.
        for (const char* id : {"cye", "arm"}) {
            ASSERT_TRUE(statuses_.find([&](const msg::ArbitrationStatus& s) { return s.robot_id() == id; }, 30s)) << id;
            ASSERT_TRUE(wait_state(id, [](const msg::RobotState&) { return true; }, 20s)) << id;
        }
        ASSERT_TRUE(requests_.wait_for_matched(1, 20s));
    }

    void submit(const std::string& robot, const std::string& id, const std::string& task, std::vector<msg::PrimitiveCall> prims,
                msg::TaskAction action = msg::TASK_EXECUTE, const std::string& program = "")
    {
        ASSERT_TRUE(requests_.write(task_request(id, task).robot(robot).action(action).primitives(prims).program(program)));
    }
    std::optional<msg::ArbitrationStatus> wait_decision(const std::string& robot, const std::string& id,
                                                        std::chrono::milliseconds timeout = 30s)
    {
        return decision(statuses_, robot, id, timeout);
    }
    bool wait_state(const std::string& robot, std::function<bool(const msg::RobotState&)> pred, std::chrono::milliseconds timeout)
    {
        return reaches(states_, robot, pred, timeout);
    }
    msg::RobotState state(const std::string& robot) { return newest(states_, robot); }
    // Runs a program named `name` on `robot`; retries until the arbiter has heard the library.
    std::optional<msg::ArbitrationStatus> execute_program(const msg::Program& p, const std::string& robot)
    {
        EXPECT_TRUE(programs_.write(p));
        for (int attempt = 0; attempt < 50; ++attempt) {
            const std::string id = p.name() + "-" + std::to_string(attempt);
            submit(robot, id, "", {}, msg::TASK_EXECUTE_PROGRAM, p.name());
            auto s = wait_decision(robot, id, 10s);
            if (!s) return s;
            if (s->last_reason().rfind("no program", 0) != 0) return s;
            programs_.wait_for_matched(1, 100ms);
        }
        return std::nullopt;
    }

    ServiceRig rig_{"arm-robots"};
    bus::Publisher<msg::TaskRequest>& requests_ = rig_.publisher(bus::topics::kTaskRequest);
    bus::Publisher<msg::Program>& programs_ = rig_.publisher(bus::topics::kProgramLibrary);
    SampleLog<msg::ArbitrationStatus>& statuses_ = rig_.log(bus::topics::kTaskStatus);
    SampleLog<msg::PrimitiveStatus>& primitives_ = rig_.log(bus::topics::kPrimitiveStatus);
    SampleLog<msg::RobotState>& states_ = rig_.log(bus::topics::kRobotState);
};

TEST_F(ArmRobots, EachMovesWhenAddressedAndRefusesWhatItLacks)
{
    EXPECT_TRUE(state("arm").joint_positions().size() == 4u);
    EXPECT_TRUE(state("cye").joint_positions().empty());
    const msg::RobotState arm0 = state("arm");
    // The mobile robot alone: the arm stays put.
    submit("cye", "c1", "Goto", {go(1.0, 0.5)});
    auto d = wait_decision("cye", "c1");
    ASSERT_TRUE(d);
    EXPECT_EQ(d->last_outcome(), msg::ARBITRATION_START) << d->last_reason();
    ASSERT_TRUE(wait_state("cye", [](const msg::RobotState& s) { return distance(s, 1.0, 0.5) < 0.1; }, 60s));
    EXPECT_NEAR(distance(state("arm"), arm0.pose().x(), arm0.pose().y()), 0, 1e-9);
    // Then both at once, each to its own target.
    const msg::RobotState cye1 = state("cye");
    submit("arm", "a1", "Goto", {go(1.1, -0.4)});
    submit("cye", "c2", "Goto", {go(0.0, 0.0)});
    ASSERT_TRUE(wait_state("arm", [](const msg::RobotState& s) { return distance(s, 1.1, -0.4) < 0.005; }, 60s))
        << state("arm").pose().x() << " " << state("arm").pose().y();
    ASSERT_TRUE(wait_state("cye", [](const msg::RobotState& s) { return distance(s, 0.0, 0.0) < 0.1; }, 60s));
    EXPECT_GT(distance(cye1, 0.0, 0.0), 0.5);
    // The arm cannot vacuum, the Cye cannot grasp: refused, with the reason.
    submit("arm", "a2", "Vacuum", {msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")})});
    d = wait_decision("arm", "a2");
    ASSERT_TRUE(d);
    EXPECT_EQ(d->last_outcome(), msg::ARBITRATION_REJECT);
    EXPECT_NE(d->last_reason().find("robot 'arm' (arm) cannot do primitive 0 'Vacuum'"), std::string::npos) << d->last_reason();
    EXPECT_NE(d->last_reason().find("Grasp"), std::string::npos) << d->last_reason();
    submit("cye", "c3", "Grasp", {grasp("close")});
    d = wait_decision("cye", "c3");
    ASSERT_TRUE(d);
    EXPECT_EQ(d->last_outcome(), msg::ARBITRATION_REJECT);
    EXPECT_NE(d->last_reason().find("robot 'cye' (mobile-vacuum) cannot do primitive 0 'Grasp'"), std::string::npos)
        << d->last_reason();
}

TEST_F(ArmRobots, AProgramWithAPrimitiveTheArmLacksIsRefusedAPickAndPlaceRuns)
{
    // A vacuum robot's program on the arm: refused, naming the primitive.
    msg::Program sweep;
    sweep.name("sweep");
    sweep.robot_kind("mobile-vacuum");
    sweep.revision(1);
    sweep.primitives({go(1.0, 0.0), msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")}), go(1.2, 0.3)});
    auto d = execute_program(sweep, "arm");
    ASSERT_TRUE(d);
    EXPECT_EQ(d->last_outcome(), msg::ARBITRATION_REJECT);
    EXPECT_NE(d->last_reason().find("cannot do primitive 1 'Vacuum'"), std::string::npos) << d->last_reason();
    // A Goto out of the arm's reach in a program: the arbiter starts it, the arm refuses
    // the primitive, and the reason is on pbi/primitive/status.
    msg::Program far;
    far.name("far");
    far.robot_kind("arm");
    far.revision(1);
    far.primitives({go(1.75, 1.5)});
    d = execute_program(far, "arm");
    ASSERT_TRUE(d);
    auto refused = primitives_.find([](const msg::PrimitiveStatus& s) { return s.robot_id() == "arm" && s.state() == msg::PRIMITIVE_REJECTED; }, 30s);
    ASSERT_TRUE(refused);
    EXPECT_NE(refused->message().find("reaches at most 1.65 m"), std::string::npos) << refused->message();
    // ... and the arbiter ends the task with that reason on pbi/task/status.
    const auto ended = statuses_.find([&](const msg::ArbitrationStatus& s) {
        return s.robot_id() == "arm" && s.last_request_id() == d->last_request_id() && s.last_outcome() == msg::ARBITRATION_COMPLETE;
    }, 30s);
    ASSERT_TRUE(ended);
    EXPECT_NE(ended->last_reason().find("primitive 0 (Goto) was rejected: Goto: parameter 'position' unreachable"),
              std::string::npos) << ended->last_reason();
    EXPECT_NE(ended->last_reason().find("reaches at most 1.65 m"), std::string::npos) << ended->last_reason();
    // Pick the cup at (1.2, 0.6) and put it down at (0.5, -1.0).
    msg::Program pick;
    pick.name("pick");
    pick.robot_kind("arm");
    pick.revision(1);
    pick.primitives({go(1.2, 0.6), grasp("close"), go(0.5, -1.0), grasp("open")});
    d = execute_program(pick, "arm");
    ASSERT_TRUE(d);
    EXPECT_NE(d->last_outcome(), msg::ARBITRATION_REJECT) << d->last_reason();
    auto grasped = primitives_.find([](const msg::PrimitiveStatus& s) {
        return s.robot_id() == "arm" && s.primitive() == "Grasp" && s.state() == msg::PRIMITIVE_SUCCEEDED &&
               s.message().rfind("grasped", 0) == 0;
    }, 60s);
    ASSERT_TRUE(grasped);
    EXPECT_EQ(grasped->message(), "grasped cup at (1.2, 0.6)");
    auto released = primitives_.find([](const msg::PrimitiveStatus& s) {
        return s.robot_id() == "arm" && s.primitive() == "Grasp" && s.state() == msg::PRIMITIVE_SUCCEEDED &&
               s.message().rfind("released", 0) == 0;
    }, 60s);
    ASSERT_TRUE(released);
    EXPECT_EQ(released->message(), "released cup at (0.5, -1)");
    EXPECT_LT(distance(state("arm"), 0.5, -1.0), 0.005);
    EXPECT_TRUE(wait_state("arm", [](const msg::RobotState& s) { return s.joint_positions().size() == 4 && s.joint_positions()[3] > 0.07; }, 10s));
}

}  // namespace
}  // namespace pbi::testing
