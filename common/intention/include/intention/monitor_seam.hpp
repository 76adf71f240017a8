// intention::MonitorSeam: the Monitor in the running system (thesis chapter 6), one Monitor
// per robot, all holding the same models. It turns what a service hears (the arbiter's
// status, the robots' primitive statuses and poses, answers to suggestions, the user's
// requests) into Monitor calls, and the Monitor's ticks into what the service publishes
// (SeamOutputs). No DDS: the messages are pbi_idl value types, handed in and out by calls.
//
// Inputs
//   on_library            the programs (name -> primitives) of every Monitor
//   on_task_status        a running task with program_name (running or suspended) is an
//                         execution: program_started once it is running first. It has
//                         ended when the arbiter reports it ARBITRATION_COMPLETE or no longer
//                         lists it; if every primitive succeeded (known from the primitive
//                         statuses, which may come after the status: waited for up to 1 s
//                         by tick()) the model is built or updated (program_ended), copied
//                         to the other robots' Monitors and saved, else program_aborted.
//                         While the robot has a program or an accepted suggestion (running,
//                         suspended or queued) it is busy: suggestions are held.
//   on_primitive_status   the spans of the running program: command ids
//                         "<request_id>/<index>.<seq>" (primitive_index), RUNNING ->
//                         primitive_started, SUCCEEDED -> (started and) primitive_ended
//   on_robot_state        a pose, on the robot's clock (stamp); a clock that goes back more
//                         than 0.5 s (the robot restarted) is continued from where it was,
//                         a jump of more than `jump` m within 0.5 s restarts recognition.
//                         Every 5 Hz tick -> an IntentionTrellis; a Monitor suggestion, when
//                         the robot is not busy -> a Suggestion (id prefix + the Monitor's
//                         id, stamped with the wall clock, its candidates) and, the first time for that id,
//                         a line "suggesting the rest of program ..."
//   on_response           ACCEPT: the remaining primitives (of the candidate the response
//                         names in program_name, else the best) as a TaskRequest TASK_EXECUTE,
//                         task "Suggestion", source "suggestion", priority `priority` (not an
//                         execution of the program: only its rest runs, so nothing is learnt
//                         from it), and a line "running the rest of program ..."; DECLINE:
//                         the program is suppressed until the user does something else, and
//                         a line "declined suggestion ...". Each suggestion id is answered
//                         once (a GUI and the voice may both answer: the first counts; the
//                         answers move the program's threshold in every Monitor and are
//                         saved with the models, restore() puts them back); an
//                         unknown id or another robot's changes nothing.
//   on_user_request       a command the user gave (Monitor::user_activity)
//   tick(now)             decides runs whose last primitive status never came (aborted)
// Ids: lines "<prefix>i<n>", requests "<prefix>s<n>", suggestions "<prefix><program>#<n>".
// Errors from the Monitor (an unknown program, a bad execution) are logged, never thrown.
// Not thread-safe: one thread calls it (the Monitor is not thread-safe either).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "intention/monitor.hpp"

namespace pbi::intention {

struct MonitorSeamConfig {
    MonitorConfig monitor;
    std::string models_file;          // where the models are kept ("": nowhere)
    int32_t priority = 3;             // of the accepted remainder's TaskRequest (programs run at 3)
    double jump = 1.0;                // m between two poses 0.5 s apart or less: recognition restarts
    std::vector<std::string> robots;  // robot ids, one Monitor each; other robots' samples are ignored
    std::string id_prefix;            // of suggestion, request and line ids (unique per process)
};

// What the seam publishes. Called from the seam's caller's thread, during its calls.
class SeamOutputs {
public:
    virtual ~SeamOutputs() = default;
    virtual void trellis(const msg::IntentionTrellis& t) = 0;
    virtual void suggestion(const msg::Suggestion& s) = 0;
    virtual void request(const msg::TaskRequest& r) = 0;  // an accepted suggestion's rest: not a user request
    virtual void interpretation(const msg::Interpretation& i) = 0;
};

// "<request_id>/<index>.<seq>" -> index, when `command_id` is a command of `request_id`.
std::optional<std::size_t> primitive_index(const std::string& command_id, const std::string& request_id);

class MonitorSeam {
public:
    // Wall time in ns since the epoch: suggestion, request and line stamps, and the 1 s
    // given to late primitive statuses.
    using WallClock = std::function<int64_t()>;
    static int64_t system_wall_ns();

    // `out` is borrowed for the seam's lifetime.
    MonitorSeam(MonitorSeamConfig config, SeamOutputs& out, WallClock wall = system_wall_ns);

    // Loads the models file (a missing file is no models; a damaged one is logged, moved
    // aside to <file>.damaged and not used). Call after the first on_library. Returns how
    // many models were restored (each to every robot's Monitor).
    std::size_t restore();

    void on_library(const std::map<std::string, msg::Program>& programs);
    void on_task_status(const msg::ArbitrationStatus& status);
    void on_robot_state(const msg::RobotState& state);
    void on_primitive_status(const msg::PrimitiveStatus& status);
    void on_user_request(const msg::TaskRequest& request);
    void on_response(const msg::SuggestionResponse& response);
    // Call at least every 100 ms with the wall clock's time.
    void tick(int64_t now_ns);

    // The robot's Monitor; nullptr for a robot not in the config.
    const Monitor* monitor(const std::string& robot) const;
    // Whether the robot runs a program or an accepted suggestion (suggestions are held).
    bool busy(const std::string& robot) const;

private:
    struct Run {
        std::string request_id;
        std::string program;
        std::size_t count = 0;
        std::set<std::size_t> started;
        long last_done = -1;  // index of the last primitive that succeeded
        int64_t ending = 0;   // wall ns when the arbiter ended it (0: running)
    };
    struct Robot {
        explicit Robot(const MonitorConfig& c) : monitor(c) {}
        Monitor monitor;
        std::optional<Run> run;
        std::set<std::string> finished;  // request ids of program runs already ended
        bool have_pose = false;
        Observation last;              // on the Monitor's clock (the robot's + offset)
        double raw_last = 0;           // the robot's clock of the last pose
        double offset = 0;             // s added to the robot's clock since it went back
        bool busy = false;                       // running a program or an accepted suggestion
        std::set<std::string> suggestion_tasks;  // request ids of accepted suggestions
        std::map<std::string, msg::Suggestion> issued;  // published id -> newest Suggestion
        std::map<std::string, std::string> monitor_id;  // published id -> the Monitor's id
    };
    Robot* robot(const std::string& id);
    double now_t(const Robot& r, int64_t stamp) const;
    void ended(const std::string& robot_id, Robot& r);
    void save();
    // A person's answers are theirs whichever robot asked: copied to every Monitor, saved.
    void share_answers(const Robot& from);
    msg::Interpretation line(const std::string& robot_id, int64_t stamp) const;

    const MonitorSeamConfig config_;
    SeamOutputs& out_;
    const WallClock wall_;
    std::map<std::string, std::unique_ptr<Robot>> robots_;
    std::set<std::string> answered_;  // robot + '\n' + suggestion id
    uint64_t seq_ = 0;
};

}  // namespace pbi::intention
