// What the end-to-end tests share (tests/e2e/scenario1, scenario2, tworobots, arm,
// security): running a launch file under `pbi up` until the simulated person is done, a
// thesis scenario's launch file, and recording each simulated robot's ground truth
// (pbi/sim/truth: the true pose, which the robot's own RobotState only believes, and the
// pellets its vacuum took up). For targets made by pbi_e2e_test (PBI_SOURCE_DIR).
#pragma once

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus.hpp"
#include "process.hpp"
#include "service_rig.hpp"

namespace pbi::testing::e2e {

struct LaunchRun {
    std::optional<int> code;  // pbi up's exit (the person's exit ends it); nullopt: it hung
    std::string log;          // everything pbi up and the services printed
    std::string steps;        // the person's STEP lines
    bool done = false;        // the person printed DONE
    // The end of the log, for a failure message.
    std::string tail(std::size_t n = 6000) const { return log.substr(log.size() > n ? log.size() - n : 0); }
};

// Runs `pbi up LAUNCH` from the source tree (the launch file's relative configs are
// deploy/...) with `env` ("K=V") added to its environment, e.g. ServiceRig::env() (the
// test's own partition), until it exits.
inline LaunchRun run_launch(const std::filesystem::path& launch, const std::string& source_dir,
                            const std::vector<std::string>& env, std::chrono::seconds quiet_limit = std::chrono::seconds(300))
{
    Process up({"/bin/sh", "-c",
                "cd " + source_dir + " && exec " + bin_dir() + "/pbi up " + launch.string() + " 2>&1"},
               env);
    LaunchRun run;
    while (auto line = up.read_line(quiet_limit)) {
        run.log += *line + "\n";
        if (line->rfind("STEP ", 0) == 0) run.steps += *line + "\n";
        if (*line == "DONE") run.done = true;
    }
    run.code = up.wait(std::chrono::seconds(30));
    return run;
}

// The services of a thesis scenario as deploy/embedded.launch starts them without the GUI:
// each field the arguments of one line after the program's name. A test changes the lines
// it needs (another robot, grammar or semantics; another person's script).
struct Scenario {
    std::string robot = "--config deploy/robot.yaml";
    std::string gesture = "--config deploy/gesture.yaml --log-level warn";
    std::string speech = "--config deploy/speech.yaml --log-level warn";
    std::string interpret = "--config deploy/interpret.yaml";  // the rig's library is added
    std::string arbiter = "--config deploy/arbiter.yaml --log-level warn";
    std::string user = "--config deploy/user.yaml";
};

// Writes `scenario` to rig.dir()/scenario.launch, pbi-interpret keeping its program
// library in scenario_library(rig), and runs it under pbi up in the rig's partition until
// the person is done (run_launch).
inline std::filesystem::path scenario_library(const ServiceRig& rig) { return rig.dir() / "programs.pb"; }
inline LaunchRun run_scenario(const ServiceRig& rig, const Scenario& scenario)
{
    const std::string launch = rig.write("scenario.launch", "pbi-robot " + scenario.robot + "\npbi-gesture " + scenario.gesture +
                                                                "\npbi-speech " + scenario.speech + "\npbi-interpret " +
                                                                scenario.interpret + " --library " +
                                                                scenario_library(rig).string() + "\npbi-arbiter " +
                                                                scenario.arbiter + "\npbi-user " + scenario.user + "\n");
    return run_launch(launch, PBI_SOURCE_DIR, rig.env());
}

// One ground-truth sample as the test received it.
struct TruthSample {
    std::chrono::steady_clock::time_point received;
    msg::SimTruth truth;
};

// Every robot's pbi/sim/truth, by robot_id.
class TruthObserver {
public:
    explicit TruthObserver(bus::Participant& participant)
        : truth_(participant.subscriber(bus::topics::kSimTruth, [this](const msg::SimTruth& t, const bus::SampleInfo& i) {
              if (!i.valid_data) return;
              std::lock_guard lock(m_);
              last_[t.robot_id()] = t;
              // A robot at rest sends the same truth at 50 Hz: keep a sample when the pose
              // moved by a millimetre or the vacuum or the pellets changed.
              auto& v = samples_[t.robot_id()];
              if (!v.empty()) {
                  const auto& a = v.back().truth;
                  if (std::hypot(a.pose().x() - t.pose().x(), a.pose().y() - t.pose().y()) < 1e-3 &&
                      a.pellets_collected() == t.pellets_collected() && a.vacuum_on() == t.vacuum_on()) {
                      return;
                  }
              }
              v.push_back({std::chrono::steady_clock::now(), t});
          }))
    {
    }

    // The samples of `robot` where something changed (empty if none came).
    std::vector<TruthSample> samples(const std::string& robot) const
    {
        std::lock_guard lock(m_);
        auto it = samples_.find(robot);
        return it == samples_.end() ? std::vector<TruthSample>{} : it->second;
    }
    std::optional<msg::SimTruth> last(const std::string& robot) const
    {
        std::lock_guard lock(m_);
        auto it = last_.find(robot);
        if (it == last_.end()) return std::nullopt;
        return it->second;
    }

private:
    mutable std::mutex m_;
    std::map<std::string, std::vector<TruthSample>> samples_;
    std::map<std::string, msg::SimTruth> last_;
    bus::Subscriber<msg::SimTruth> truth_;
};


// The arbiter's decisions (pbi/task/status samples whose outcome or request changed), and
// every robot's believed state, by robot_id.
class DecisionObserver {
public:
    explicit DecisionObserver(bus::Participant& participant)
        : status_(participant.subscriber(bus::topics::kTaskStatus,
                                         [this](const msg::ArbitrationStatus& s, const bus::SampleInfo& i) {
                                             if (!i.valid_data) return;
                                             std::lock_guard lock(m_);
                                             last_status_[s.robot_id()] = std::chrono::steady_clock::now();
                                             auto& v = decisions_[s.robot_id()];
                                             if (v.empty() || v.back().last_outcome() != s.last_outcome() ||
                                                 v.back().last_request_id() != s.last_request_id() ||
                                                 v.back().running().size() != s.running().size()) {
                                                 v.push_back(s);
                                             }
                                         })),
          states_(participant.subscriber(bus::topics::kRobotState, [this](const msg::RobotState& s, const bus::SampleInfo& i) {
              if (!i.valid_data) return;
              std::lock_guard lock(m_);
              states_last_[s.robot_id()] = s;
          }))
    {
    }

    std::vector<msg::ArbitrationStatus> decisions(const std::string& robot) const
    {
        std::lock_guard lock(m_);
        auto it = decisions_.find(robot);
        return it == decisions_.end() ? std::vector<msg::ArbitrationStatus>{} : it->second;
    }
    std::optional<msg::RobotState> state(const std::string& robot) const
    {
        std::lock_guard lock(m_);
        auto it = states_last_.find(robot);
        if (it == states_last_.end()) return std::nullopt;
        return it->second;
    }
    // The decisions' trace and how long ago the arbiter's last status (its heartbeat) came:
    // a silent arbiter shows as a long silence, not as a missing decision.
    std::string report(const std::string& robot) const
    {
        std::string out = trace(decisions(robot));
        std::lock_guard lock(m_);
        auto it = last_status_.find(robot);
        if (it == last_status_.end()) return out + "no status of " + robot + " received\n";
        const double ago = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second).count();
        return out + "the last status of " + robot + " came " + std::to_string(ago) + " s ago\n";
    }
    // One line per decision, for failure messages.
    static std::string trace(const std::vector<msg::ArbitrationStatus>& decisions)
    {
        std::string out;
        for (const auto& d : decisions) {
            out += std::to_string(d.last_outcome()) + " " + d.last_request_id() + " running=" +
                   (d.running().empty() ? std::string("-") : d.running()[0].task() + "/" + d.running()[0].program_name()) +
                   " " + d.last_reason() + "\n";
        }
        return out;
    }

private:
    mutable std::mutex m_;
    std::map<std::string, std::vector<msg::ArbitrationStatus>> decisions_;
    std::map<std::string, std::chrono::steady_clock::time_point> last_status_;
    std::map<std::string, msg::RobotState> states_last_;
    bus::Subscriber<msg::ArbitrationStatus> status_;
    bus::Subscriber<msg::RobotState> states_;
};

}  // namespace pbi::testing::e2e
