// The IntentionSeam of pbi-interpret over common/intention's Monitor (thesis chapter 6 in
// the running system): one Monitor per configured robot, all holding the same models.
//
//   on_library            the programs (name -> primitives) of every Monitor
//   on_task_status        a running task with program_name is an execution: program_started,
//                         and at its ARBITRATION_COMPLETE program_ended when every primitive
//                         succeeded (else program_aborted); the model is built or updated,
//                         copied to the other robots' Monitors and saved (atomically)
//   on_primitive_status   the spans: command ids "<request_id>/<index>.<seq>" of the
//                         running program, RUNNING -> primitive_started, SUCCEEDED -> ended
//   on_robot_state        recognition: every 5 Hz tick -> IntentionTrellis, and sometimes a
//                         Suggestion (not while the robot runs a program or an accepted
//                         suggestion)
//   on_response           ACCEPT: the remaining primitives as a TaskRequest TASK_EXECUTE,
//                         source "suggestion", low priority (not an execution of the program:
//                         only its rest runs, so nothing is learnt from it); DECLINE: the
//                         program is suppressed until the user does something else
//   on_user_request       a command the user gave (Monitor::user_activity)
// Each suggestion made / accepted / declined is also an Interpretation line for the GUI.
// Everything is called from the service loop (the Monitor is not thread-safe).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "intention/monitor.hpp"
#include "intention_seam.hpp"

namespace pbi::interpret_service {

struct IntentionConfig {
    bool enable = true;
    intention::MonitorConfig monitor;
    std::string models_file;          // where the models are kept (next to the library)
    int32_t priority = 3;             // of the accepted remainder (programs run at 3)
    double jump = 1.0;                // m between two poses 0.5 s apart or less: recognition restarts
    std::vector<std::string> robots;  // one Monitor each
    std::string id_prefix;            // of suggestion and request ids (unique per process)
};

// Reads the `intention.*` keys of the config (before reject_unknown). `dir` is the
// config's folder (relative paths), `library` the library file (the default models file
// is next to it: programs.pb -> programs.models.pb).
IntentionConfig read_intention_config(app::ConfigFile& file, const std::string& dir, const std::string& library);

class IntentionOutputs {
public:
    virtual ~IntentionOutputs() = default;
    virtual void trellis(const msg::IntentionTrellis& t) = 0;
    virtual void suggestion(const msg::Suggestion& s) = 0;
    virtual void request(const msg::TaskRequest& r) = 0;  // not a user request
    virtual void interpretation(const msg::Interpretation& i) = 0;
};

class MonitorSeam : public IntentionSeam {
public:
    MonitorSeam(IntentionConfig config, IntentionOutputs& out);

    // Loads the models file (a missing file is no models; a damaged one is logged, moved
    // aside to <file>.damaged and not used). Call after the first on_library. Returns how
    // many models were restored.
    std::size_t restore();

    void on_library(const std::map<std::string, msg::Program>& programs) override;
    void on_task_status(const msg::ArbitrationStatus& status) override;
    bool wants_robot_state() const override { return true; }
    void on_robot_state(const msg::RobotState& state) override;
    bool wants_primitive_status() const override { return true; }
    void on_primitive_status(const msg::PrimitiveStatus& status) override;
    void on_user_request(const msg::TaskRequest& request) override;
    void on_response(const msg::SuggestionResponse& response) override;
    void tick(int64_t now_ns) override;

    const intention::Monitor* monitor(const std::string& robot) const;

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
        explicit Robot(const intention::MonitorConfig& c) : monitor(c) {}
        intention::Monitor monitor;
        std::optional<Run> run;
        std::set<std::string> finished;  // request ids of program runs already ended
        bool have_pose = false;
        intention::Observation last;  // on the Monitor's clock (the robot's + offset)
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
    msg::Interpretation line(const std::string& robot_id, int64_t stamp) const;

    IntentionConfig config_;
    IntentionOutputs& out_;
    std::map<std::string, std::unique_ptr<Robot>> robots_;
    std::set<std::string> answered_;  // robot + '\n' + suggestion id
    uint64_t seq_ = 0;
};

}  // namespace pbi::interpret_service
