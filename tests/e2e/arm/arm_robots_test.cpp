// Issue 14: two robots of different kinds under one pbi-arbiter, each its own pbi-robot
// process: the simulated Cye (kind mobile-vacuum, id "cye") and the simulated arm (kind
// arm, id "arm"). Each moves when addressed and only then; a primitive or a program the
// addressed robot lacks is refused with the reason on pbi/task/status (by the arbiter, or
// by the arm, which the arbiter reports when the task ends); a pick-and-place
// program runs on the arm, its Grasp statuses saying what was picked up and where it
// was put down.
#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>

#include <gtest/gtest.h>

#include "bus/bus.hpp"
#include "process.hpp"
#include <pbi_idl/parameters.hpp>

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

msg::PrimitiveCall go(double x, double y) { return msg::primitive_call("Goto", {msg::point_parameter("position", x, y)}); }
msg::PrimitiveCall grasp(const std::string& state)
{
    return msg::primitive_call("Grasp", {msg::word_parameter("state", state)});
}

class ArmRobots : public ::testing::Test {
protected:
    void SetUp() override
    {
        dir_ = fs::temp_directory_path() / ("pbi-arm-robots-" + std::to_string(::getpid()) + "-" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
        const std::string deploy = std::string(PBI_SOURCE_DIR) + "/deploy";
        std::ofstream(dir_ / "cye.yaml") << "world: " << deploy << "/worlds/lab.world\ntime_scale: 4\nlog_level: warn\n";
        std::ofstream(dir_ / "arm.yaml") << "kind: arm\nworld: " << deploy << "/worlds/table.world\ntime_scale: 4\n"
                                         << "log_level: warn\nlinks: [0.8, 0.6, 0.25]\nhome: [0.0, 1.8, 1.2]\n";
        std::ofstream(dir_ / "arbiter.yaml") << "policy: " << deploy << "/arbitration-policy.yaml\n"
                                             << "heartbeat_period: 0.1\nlog_level: warn\n";
        const std::string part = unique_partition();
        env_ = {part};
        ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);

        participant_ = std::make_unique<bus::Participant>(bus::BusConfig::from_env("arm-robots-test"));
        requests_.emplace(participant_->publisher(bus::topics::kTaskRequest));
        programs_.emplace(participant_->publisher(bus::topics::kProgramLibrary));
        statuses_.emplace(participant_->subscriber(bus::topics::kTaskStatus,
                                                   [this](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) {
                                                       std::lock_guard lock(m_);
                                                       if (i.valid_data) status_log_.push_back(s);
                                                       cv_.notify_all();
                                                   }));
        primitive_.emplace(participant_->subscriber(bus::topics::kPrimitiveStatus,
                                                    [this](const msg::PrimitiveStatus& s, const bus::SampleInfo& i) {
                                                        std::lock_guard lock(m_);
                                                        if (i.valid_data) primitive_log_.push_back(s);
                                                        cv_.notify_all();
                                                    }));
        states_.emplace(participant_->subscriber(bus::topics::kRobotState,
                                                 [this](const msg::RobotState& s, const bus::SampleInfo& i) {
                                                     std::lock_guard lock(m_);
                                                     if (i.valid_data) state_[s.robot_id()] = s;
                                                     cv_.notify_all();
                                                 }));
        arbiter_ = std::make_unique<Process>(
            std::vector<std::string>{bin_dir() + "/pbi-arbiter", "--config", (dir_ / "arbiter.yaml").string()}, env_);
        cye_ = std::make_unique<Process>(
            std::vector<std::string>{bin_dir() + "/pbi-robot", "--config", (dir_ / "cye.yaml").string(), "--robot-id", "cye"},
            env_);
        arm_ = std::make_unique<Process>(
            std::vector<std::string>{bin_dir() + "/pbi-robot", "--config", (dir_ / "arm.yaml").string(), "--robot-id", "arm"},
            env_);
        // Ready when the arbiter knows both robots (a status for each) and hears us.
        for (const char* id : {"cye", "arm"}) {
            ASSERT_TRUE(wait_status([&](const msg::ArbitrationStatus& s) { return s.robot_id() == id; }, 30s)) << id;
            ASSERT_TRUE(wait_state(id, [](const msg::RobotState&) { return true; }, 20s)) << id;
        }
        ASSERT_TRUE(requests_->wait_for_matched(1, 20s));
    }
    void TearDown() override
    {
        for (auto* p : {&arbiter_, &cye_, &arm_}) {
            if (*p) {
                (*p)->signal(SIGTERM);
                EXPECT_EQ((*p)->wait(10s), std::optional<int>(0));
            }
        }
        arbiter_.reset();
        cye_.reset();
        arm_.reset();
        statuses_.reset();
        primitive_.reset();
        states_.reset();
        requests_.reset();
        programs_.reset();
        participant_.reset();
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    void submit(const std::string& robot, const std::string& id, const std::string& task, std::vector<msg::PrimitiveCall> prims,
                msg::TaskAction action = msg::TASK_EXECUTE, const std::string& program = "")
    {
        msg::TaskRequest q;
        q.robot_id(robot);
        q.request_id(id);
        q.action(action);
        q.task(task);
        q.priority(5);
        q.primitives(std::move(prims));
        q.program_name(program);
        q.source("test");
        ASSERT_TRUE(requests_->write(q));
    }
    std::optional<msg::ArbitrationStatus> wait_status(std::function<bool(const msg::ArbitrationStatus&)> pred,
                                                      std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        std::optional<msg::ArbitrationStatus> found;
        cv_.wait_for(lock, timeout, [&] {
            for (const auto& s : status_log_) {
                if (pred(s)) {
                    found = s;
                    return true;
                }
            }
            return false;
        });
        return found;
    }
    std::optional<msg::ArbitrationStatus> wait_decision(const std::string& robot, const std::string& id,
                                                        std::chrono::milliseconds timeout = 30s)
    {
        return wait_status([&](const msg::ArbitrationStatus& s) { return s.robot_id() == robot && s.last_request_id() == id; },
                           timeout);
    }
    std::optional<msg::PrimitiveStatus> wait_primitive(std::function<bool(const msg::PrimitiveStatus&)> pred,
                                                       std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        std::optional<msg::PrimitiveStatus> found;
        cv_.wait_for(lock, timeout, [&] {
            for (const auto& s : primitive_log_) {
                if (pred(s)) {
                    found = s;
                    return true;
                }
            }
            return false;
        });
        return found;
    }
    bool wait_state(const std::string& robot, std::function<bool(const msg::RobotState&)> pred, std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return state_.count(robot) && pred(state_[robot]); });
    }
    msg::RobotState state(const std::string& robot)
    {
        std::lock_guard lock(m_);
        return state_[robot];
    }
    // Runs a program named `name` on `robot`; retries until the arbiter has heard the library.
    std::optional<msg::ArbitrationStatus> execute_program(const msg::Program& p, const std::string& robot)
    {
        EXPECT_TRUE(programs_->write(p));
        for (int attempt = 0; attempt < 50; ++attempt) {
            const std::string id = p.name() + "-" + std::to_string(attempt);
            submit(robot, id, "", {}, msg::TASK_EXECUTE_PROGRAM, p.name());
            auto s = wait_decision(robot, id, 10s);
            if (!s) return s;
            if (s->last_reason().rfind("no program", 0) != 0) return s;
            programs_->wait_for_matched(1, 100ms);
        }
        return std::nullopt;
    }

    fs::path dir_;
    std::vector<std::string> env_;
    std::unique_ptr<bus::Participant> participant_;
    std::optional<bus::Publisher<msg::TaskRequest>> requests_;
    std::optional<bus::Publisher<msg::Program>> programs_;
    std::optional<bus::Subscriber<msg::ArbitrationStatus>> statuses_;
    std::optional<bus::Subscriber<msg::PrimitiveStatus>> primitive_;
    std::optional<bus::Subscriber<msg::RobotState>> states_;
    std::unique_ptr<Process> arbiter_, cye_, arm_;

    std::mutex m_;
    std::condition_variable cv_;
    std::vector<msg::ArbitrationStatus> status_log_;   // guarded by m_
    std::vector<msg::PrimitiveStatus> primitive_log_;  // guarded by m_
    std::map<std::string, msg::RobotState> state_;     // guarded by m_
};

double distance(const msg::RobotState& s, double x, double y) { return std::hypot(s.pose().x() - x, s.pose().y() - y); }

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
    auto refused = wait_primitive([](const msg::PrimitiveStatus& s) { return s.robot_id() == "arm" && s.state() == msg::PRIMITIVE_REJECTED; }, 30s);
    ASSERT_TRUE(refused);
    EXPECT_NE(refused->message().find("reaches at most 1.65 m"), std::string::npos) << refused->message();
    // ... and the arbiter ends the task with that reason on pbi/task/status.
    const auto ended = wait_status([&](const msg::ArbitrationStatus& s) {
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
    auto grasped = wait_primitive([](const msg::PrimitiveStatus& s) {
        return s.robot_id() == "arm" && s.primitive() == "Grasp" && s.state() == msg::PRIMITIVE_SUCCEEDED &&
               s.message().rfind("grasped", 0) == 0;
    }, 60s);
    ASSERT_TRUE(grasped);
    EXPECT_EQ(grasped->message(), "grasped cup at (1.2, 0.6)");
    auto released = wait_primitive([](const msg::PrimitiveStatus& s) {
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
