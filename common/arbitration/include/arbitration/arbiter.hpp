// The arbiter's logic (thesis 5.3): one running task per robot, the others suspended
// (preempted, most recent resumes first) or queued (FIFO), each new request decided by
// the PolicyTree; tasks run as sequences of primitives sent to the robot's executor.
//
//   reads   pbi/task/request         TaskRequest           -> on_request()
//           pbi/primitive/status     PrimitiveStatus       -> on_primitive_status()
//           pbi/robot/capabilities   RobotCapabilities     -> on_capabilities()
//           pbi/program/library      Program               -> on_program()
//   writes  pbi/primitive/command    PrimitiveCommand      (Outputs::command, at once)
//           pbi/task/status          ArbitrationStatus     (Outputs::status, from tick():
//                                    every robot that changed since its last status (at
//                                    most one per status_min_period while its lists are
//                                    long), and every known
//                                    robot each heartbeat_period: the robot executor's
//                                    deadman heartbeat)
//           pbi/program/command      ProgramCommand SAVE   (Outputs::program, when a
//                                    recorded program is finished; pbi-interpret, the
//                                    library's writer, stores and publishes it)
// Before the first sample it knows no robot and publishes nothing.
//
// Requests: TASK_EXECUTE runs its primitives (a request with none whose task names a
// primitive the robot advertises runs that primitive without parameters);
// TASK_EXECUTE_PROGRAM the program from the library; TASK_START_PROGRAMMING /
// TASK_FINISH_PROGRAMMING switch learning mode (every primitive that SUCCEEDED while
// learning is appended, with the parameters it ran with); TASK_CANCEL drops all.
// A request is REJECTED, with a one-line reason in last_reason, when the robot has not
// advertised capabilities, a primitive or parameter does not fit them, a precondition
// is unknown, or (robot idle) a precondition does not hold.
//
// Suspending or dropping a task whose primitive is on the robot first sends a Stop
// (command id "<request_id>/halt") when the robot advertises Stop, so the suspended
// primitive does not keep running; on resume that primitive is sent again whole.
// Statuses of commands the arbiter no longer waits for are ignored.
//
// Preconditions the arbiter evaluates: "idle" (no task running), "vacuum_on",
// "vacuum_off" (from the last Vacuum primitive that succeeded; off at start).
//
// Times are nanoseconds passed in by the caller (the injected clock). Not thread-safe:
// one thread calls it. `out` is borrowed for the arbiter's lifetime.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "arbitration/policy.hpp"

namespace pbi::arbitration {

struct ArbiterConfig {
    double heartbeat_period = 0.2;      // s between ArbitrationStatus samples per robot (< the robot's deadman)
    double status_min_period = 0.1;     // s: a change is published at once, unless the robot has more
                                        // than status_coalesce_above suspended + queued tasks and
                                        // its last status is younger than this; then it waits that
                                        // long (a burst of requests costs few big statuses, not one each)
    std::size_t status_coalesce_above = 64;
    std::size_t status_list_limit = 1000;  // at most this many suspended / queued summaries per status
    // Robots that have not announced capabilities but were named by a request are tracked
    // (so the requester gets a REJECT status) up to this many; requests for further unknown
    // robots are rejected in the decision log only, so invented robot ids cannot grow the
    // arbiter and every status reader without bound.
    std::size_t unknown_robot_limit = 64;
};

class Outputs {
public:
    virtual ~Outputs() = default;
    virtual void command(const msg::PrimitiveCommand& c) = 0;
    virtual void status(const msg::ArbitrationStatus& s) = 0;
    virtual void program(const msg::Program& p) = 0;
    // Every decision as it is made (for the log); statuses are coalesced per tick.
    virtual void decision(const std::string& /*robot_id*/, msg::ArbitrationOutcome /*outcome*/,
                          const std::string& /*request_id*/, const std::string& /*reason*/) {}
};

class Arbiter {
public:
    Arbiter(ArbiterConfig config, PolicyTree policy, Outputs& out);

    // Capabilities with a newer stamp than the robot's last are a restarted executor (it
    // announces them once, when it starts): the primitive it was running died with the
    // old one and will report nothing, so the running task ends with that reason and the
    // next one starts (before, it stayed "running" until a Stop).
    void on_capabilities(const msg::RobotCapabilities& caps, int64_t now_ns);
    void on_program(const msg::Program& program);
    void on_program_removed(const std::string& name);
    void on_request(const msg::TaskRequest& request, int64_t now_ns);
    void on_primitive_status(const msg::PrimitiveStatus& status, int64_t now_ns);
    // Publishes the statuses due (see above).
    void tick(int64_t now_ns);
    // When tick() has something to publish next (<= now: at once); heartbeat_period
    // ahead when no robot is known.
    int64_t next_tick(int64_t now_ns) const;
    // On the way out: a Stop to every robot with a primitive on it, every task dropped
    // with `reason`, and a last status per robot.
    void shutdown(const std::string& reason, int64_t now_ns);

    // The status of one robot as it would be published now (nullopt: unknown robot).
    std::optional<msg::ArbitrationStatus> status(const std::string& robot_id, int64_t now_ns) const;
    std::vector<std::string> robots() const;
    const ArbiterConfig& config() const { return config_; }

private:
    struct Task {
        msg::TaskRequest request;
        std::vector<msg::PrimitiveCall> primitives;
        std::size_t next = 0;  // the primitive running or next
    };
    struct Robot {
        std::string id;
        std::optional<msg::RobotCapabilities> caps;
        std::optional<Task> running;
        std::string command_id;  // of the running task's primitive on the robot; empty: none
        std::vector<Task> suspended;  // back = most recent
        std::deque<Task> queued;
        msg::ArbitrationOutcome last_outcome = msg::ARBITRATION_NONE;
        std::string last_request_id, last_reason;
        bool learning = false;
        std::string learning_program;
        std::vector<msg::PrimitiveCall> recorded;
        bool vacuum_on = false;
        bool dirty = false;
        int64_t last_published = 0;
        bool published = false;
    };

    Robot& robot(const std::string& id);
    void decide(Robot& r, const std::string& request_id, msg::ArbitrationOutcome o, const std::string& reason);
    std::optional<std::string> check(const Robot& r, const msg::TaskRequest& q, std::vector<msg::PrimitiveCall>& prims) const;
    std::optional<std::string> check_preconditions(const Robot& r, const msg::TaskRequest& q, bool& met) const;
    std::string postcondition(const Robot& r, const Task& t) const;
    void halt(Robot& r, const std::string& request_id, int64_t now);
    void send(Robot& r, int64_t now);
    void finish_running(Robot& r, const std::string& why, int64_t now);
    void start_next(Robot& r, int64_t now);

    const ArbiterConfig config_;
    const PolicyTree policy_;
    Outputs& out_;
    std::map<std::string, Robot> robots_;
    std::map<std::string, msg::Program> library_;
    uint64_t seq_ = 0;
};

}  // namespace pbi::arbitration
