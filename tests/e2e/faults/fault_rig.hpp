// Fault injection on the services of thesis scenario 1, shared by the short
// e2e test (faults_test.cpp) and the long run (`pbi bench faults`, tests/bench/faults).
//
// pbi up runs pbi-robot, pbi-gesture, pbi-speech, pbi-interpret and pbi-arbiter from
// deploy/*.yaml as `restart` lines (deploy/embedded.launch without the GUI and the
// simulated person). The program library holds scenario 1's program "one" (two Gotos),
// saved over the bus at the start. A trial executes "one", SIGKILLs one service at a
// random moment while the robot drives, and measures:
//   - for the arbiter: the time from the kill until the robot's RobotState shows zero
//     velocity (pbi-robot's deadman, deploy/robot.yaml: 1 s without heartbeat), and
//     whether the deadman stopped it: when pbi up's restarted arbiter heartbeats within
//     the deadman time, the robot finishes the dead arbiter's primitive instead (found
//     here; the new arbiter does not know that primitive);
//   - for the robot: whether pbi-arbiter still runs the task whose primitive died with
//     pbi-robot (it used to wait for that primitive's status; now the restarted robot's
//     capabilities end it); if it does, a Stop request, as a person would give, clears
//     it (needed_stop);
//   - that pbi up restarts the service (a new pid), and the time until the system runs
//     programs again (the kill until the re-executed program "one" moves the robot);
//   - that the re-executed program completes (the arbiter reports its COMPLETE); the
//     request is repeated every 2 s while the robot does not move (attempts);
//   - that the library file still reads and holds "one" exactly as saved.
// Deaths that were not injected (a crash, e.g. in Fast DDS's shared-memory cleanup after
// a SIGKILL) are counted from pbi up's "exited with" lines.
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bus/bus.hpp"
#include "messages.hpp"
#include "process.hpp"
#include "store/library.hpp"
#include <pbi_idl/parameters.hpp>
#include <pbi_idl/pbi_reflect.hpp>

namespace pbi::faults {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline const std::vector<std::string> kServices{"pbi-robot", "pbi-gesture", "pbi-speech", "pbi-interpret", "pbi-arbiter"};

struct Trial {
    std::string service;
    double kill_after_s = 0;    // from the robot's first motion
    double stop_delay_s = -1;   // arbiter kills: kill -> zero velocity
    double recovery_s = -1;     // kill -> the re-executed program moves the robot
    bool restarted = false;
    int attempts = 0;           // requests of the re-execution until the robot moved
    bool deadman = false;       // arbiter kills: pbi-robot's deadman stopped the primitive
    bool needed_stop = false;   // the restarted system kept a task running; a Stop cleared it
    bool completed = false;     // the re-executed program's COMPLETE
    bool library_intact = false;
    std::string error;          // empty when everything above held
};

class FaultRig {
public:
    // `source` is the source tree (deploy/ configs), `work` a fresh directory.
    // `env` ("K=V") goes to pbi up and so to every service (e.g. a DDS profile).
    FaultRig(fs::path source, fs::path work, int max_restarts, std::vector<std::string> env = {})
        : source_(std::move(source)), work_(std::move(work)), max_restarts_(max_restarts), env_(std::move(env))
    {
    }
    ~FaultRig() { stop(); }

    // Starts the services under pbi up, waits until they run and stores program "one".
    // Returns an error, empty when ready.
    std::string start()
    {
        fs::create_directories(work_);
        library_ = work_ / "programs.pb";
        std::ofstream(work_ / "faults.launch")
            << "restart pbi-robot --config deploy/robot.yaml\n"
            << "restart pbi-gesture --config deploy/gesture.yaml --log-level warn\n"
            << "restart pbi-speech --config deploy/speech.yaml --log-level warn\n"
            << "restart pbi-interpret --config deploy/interpret.yaml --log-level warn --library " << library_.string() << "\n"
            << "restart pbi-arbiter --config deploy/arbiter.yaml --log-level warn\n";
        participant_ = std::make_unique<bus::Participant>(bus::BusConfig::from_env("fault-rig"));
        requests_.emplace(participant_->publisher(bus::topics::kTaskRequest));
        program_commands_.emplace(participant_->publisher(bus::topics::kProgramCommand));
        states_.emplace(participant_->subscriber(bus::topics::kRobotState, [this](const msg::RobotState& s, const bus::SampleInfo&) {
            if (s.robot_id() != kRobot) return;
            std::lock_guard lock(m_);
            const bool still = std::abs(s.velocity().vx()) < 1e-6 && std::abs(s.velocity().omega()) < 1e-6;
            last_state_ = Clock::now();
            moving_ = !still;
            if (still && !stopped_at_) stopped_at_ = last_state_;
            if (!still) stopped_at_.reset();
            cv_.notify_all();
        }));
        statuses_.emplace(participant_->subscriber(bus::topics::kTaskStatus, [this](const msg::ArbitrationStatus& s, const bus::SampleInfo&) {
            if (s.robot_id() != kRobot) return;
            std::lock_guard lock(m_);
            last_status_ = Clock::now();
            running_ = !s.running().empty();
            if (s.last_outcome() == msg::ARBITRATION_COMPLETE) completed_.push_back(s.last_request_id());
            cv_.notify_all();
        }));
        primitive_statuses_.emplace(participant_->subscriber(bus::topics::kPrimitiveStatus, [this](const msg::PrimitiveStatus& st, const bus::SampleInfo&) {
            if (st.robot_id() != kRobot || st.message().find("deadman") == std::string::npos) return;
            std::lock_guard lock(m_);
            deadman_at_ = Clock::now();
        }));
        library_sub_.emplace(participant_->subscriber(bus::topics::kProgramLibrary, [this](const msg::Program& p, const bus::SampleInfo&) {
            std::lock_guard lock(m_);
            if (p.name() == "one") have_program_ = true;
            cv_.notify_all();
        }));

        up_ = std::make_unique<testing::Process>(std::vector<std::string>{
            "/bin/sh", "-c",
            "cd " + source_.string() + " && exec " + testing::bin_dir() + "/pbi up --max-restarts " +
                std::to_string(max_restarts_) + " " + (work_ / "faults.launch").string() + " 2>&1"},
            env_);
        reader_ = std::thread([this] { read_up(); });

        if (!wait_ready(90s, false)) return "the services did not come up: " + readiness();
        // Scenario 1's program: two Gotos (the two pointed targets), saved as the arbiter would.
        msg::ProgramCommand c;
        c.command_id("fault-rig-save");
        c.action(msg::PROGRAM_SAVE);
        c.source("fault-rig");
        msg::Program p;
        p.name("one");
        p.robot_kind("mobile-vacuum");
        p.primitives({goto_call(1.2, 0.6), goto_call(0.2, -0.3)});
        c.target(p);
        if (!program_commands_->wait_for_matched(1, 30s)) return "pbi-interpret does not read pbi/program/command";
        if (auto st = program_commands_->write(c); !st) return st.error().message();
        {
            std::unique_lock lock(m_);
            if (!cv_.wait_for(lock, 30s, [&] { return have_program_; })) return "program 'one' was not published";
        }
        try {
            const auto lib = store::ProgramLibrary::read(library_);
            if (!lib.count("one")) return "program 'one' is not in " + library_.string();
            saved_ = msg::to_json(lib.at("one")).dump();
        } catch (const std::exception& e) {
            return std::string("the library does not read: ") + e.what();
        }
        return {};
    }

    void stop()
    {
        if (up_) {
            up_->signal(SIGINT);
            up_->wait(30s);
        }
        if (reader_.joinable()) reader_.join();
        up_.reset();
    }

    Trial run(const std::string& service, std::mt19937& rng)
    {
        Trial t;
        t.service = service;
        const int n = ++trials_;
        if (!wait_ready(60s, true)) {
            t.error = "not ready before the trial: " + readiness();
            return t;
        }
        const int old_pid = pid_of(service);
        const std::string first = "fault-" + std::to_string(n);
        int attempts = 0;
        if (execute_until_moving(first, attempts).empty()) {
            t.error = "program 'one' did not move the robot";
            return t;
        }
        std::uniform_real_distribution<double> when(0.0, 2.0);
        t.kill_after_s = when(rng);
        std::this_thread::sleep_for(std::chrono::duration<double>(t.kill_after_s));
        {
            std::lock_guard lock(m_);
            injected_.push_back(old_pid);  // before the kill: pbi up's line may come at once
        }
        const auto killed = Clock::now();
        ::kill(old_pid, SIGKILL);
        if (service == "pbi-arbiter") {
            std::unique_lock lock(m_);
            if (!moving_) {
                t.stop_delay_s = 0;  // between the two Gotos
            } else if (cv_.wait_for(lock, 30s, [&] { return stopped_at_ && *stopped_at_ > killed; })) {
                t.stop_delay_s = std::chrono::duration<double>(*stopped_at_ - killed).count();
            }
            t.deadman = deadman_at_ && *deadman_at_ > killed;
        }
        // pbi up starts it again.
        {
            std::unique_lock lock(m_);
            t.restarted = cv_.wait_for(lock, 20s, [&] { return pids_.count(service) && pids_[service] != old_pid; });
        }
        if (!t.restarted) {
            t.error = service + " was not restarted";
            return t;
        }
        // The interrupted program ends (completes, or fails with the robot) or is gone with
        // the arbiter; then "one" is executed again and must complete.
        if (!wait_ready(20s, true)) {
            // Still a task running: pbi-arbiter waits for the status of a primitive that
            // the killed pbi-robot never finished (the restarted robot's capabilities
            // should have ended it). A person says "stop".
            if (wait_ready(10s, false)) {
                t.needed_stop = true;
                stop_request("fault-" + std::to_string(n) + "-stop");
            }
            if (!wait_ready(30s, true)) {
                t.error = "not ready after the restart: " + readiness();
                return t;
            }
        }
        // A restarted arbiter refuses "one" until pbi-interpret's library reached it (a
        // state topic: a late joiner gets it within moments); the request is repeated
        // every 2 s, as a person would, and the attempts counted.
        const std::string again = execute_until_moving(first + "-again", t.attempts);
        if (!again.empty()) t.recovery_s = std::chrono::duration<double>(Clock::now() - killed).count();
        {
            std::unique_lock lock(m_);
            t.completed = cv_.wait_for(lock, 60s, [&] {
                return std::find(completed_.begin(), completed_.end(), again) != completed_.end();
            });
        }
        t.library_intact = library_intact();
        if (!refused_write_.empty()) t.error = "a request was not written: " + refused_write_;
        else if (t.recovery_s < 0) t.error = "the re-executed program did not move the robot";
        else if (!t.completed) t.error = "the re-executed program did not complete";
        else if (!t.library_intact) t.error = "the library changed: " + library_error_;
        return t;
    }

    // Deaths pbi up reported that no trial injected, as "pbi-x exited with N" lines.
    std::vector<std::string> unexpected_deaths()
    {
        std::lock_guard lock(m_);
        return unexpected_;
    }
    std::string log()
    {
        std::lock_guard lock(m_);
        return log_.size() > 8000 ? log_.substr(log_.size() - 8000) : log_;
    }

private:
    static constexpr const char* kRobot = "cye";

    static msg::PrimitiveCall goto_call(double x, double y)
    {
        return msg::primitive_call("Goto", {msg::point_parameter("position", x, y)});
    }

    void stop_request(const std::string& id)
    {
        write_request(testing::task_request(id, "Stop").robot(kRobot).priority(10).source("fault-rig"));
    }

    void execute(const std::string& id)
    {
        write_request(testing::task_request(id, "one")
                          .robot(kRobot)
                          .action(msg::TASK_EXECUTE_PROGRAM)
                          .program("one")
                          .priority(3)
                          .postcondition("position")
                          .source("fault-rig"));
    }

    // A request the middleware refused is kept for the trial's error.
    void write_request(const msg::TaskRequest& r)
    {
        if (auto st = requests_->write(r); !st) refused_write_ = st.error().message();
    }

    // Requests "one" (ids prefix-1, prefix-2, ...) every 2 s until the robot moves, at
    // most 10 times: the arbiter refuses it until pbi-interpret's library reached it.
    // Returns the id that moved the robot, empty if none did.
    std::string execute_until_moving(const std::string& prefix, int& attempts)
    {
        for (attempts = 1; attempts <= 10; ++attempts) {
            const std::string id = prefix + "-" + std::to_string(attempts);
            execute(id);
            if (wait_moving(2s)) return id;
        }
        return {};
    }

    // Fresh robot states and arbiter heartbeats, every service running, and (if `idle`)
    // no task running on the robot.
    bool wait_ready(std::chrono::milliseconds timeout, bool idle)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] {
            const auto now = Clock::now();
            const bool fresh = last_state_ && now - *last_state_ < 500ms && last_status_ && now - *last_status_ < 1s;
            const bool all = std::all_of(kServices.begin(), kServices.end(), [&](const std::string& s) { return pids_.count(s) > 0; });
            return fresh && all && (!idle || (!running_ && !moving_));
        });
    }
    std::string readiness()
    {
        std::lock_guard lock(m_);
        std::ostringstream o;
        o << "states " << (last_state_ ? "yes" : "no") << ", heartbeats " << (last_status_ ? "yes" : "no") << ", running "
          << running_ << ", moving " << moving_ << ", services";
        for (const auto& [s, p] : pids_) o << ' ' << s << '=' << p;
        return o.str();
    }
    bool wait_moving(std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return moving_; });
    }

    bool library_intact()
    {
        try {
            const auto lib = store::ProgramLibrary::read(library_);
            if (lib.size() != 1 || !lib.count("one")) {
                library_error_ = std::to_string(lib.size()) + " programs";
                return false;
            }
            const std::string now = msg::to_json(lib.at("one")).dump();
            if (now != saved_) {
                library_error_ = now;
                return false;
            }
            return true;
        } catch (const std::exception& e) {
            library_error_ = e.what();
            return false;
        }
    }

    int pid_of(const std::string& s)
    {
        std::lock_guard lock(m_);
        return pids_.count(s) ? pids_[s] : -1;
    }

    // pbi up's "started pbi-x (pid N)" and "pbi-x exited with N" lines.
    void read_up()
    {
        while (auto line = up_->read_line(600s)) {
            std::lock_guard lock(m_);
            log_ += *line + "\n";
            const auto started = line->find("pbi up: started ");
            if (started != std::string::npos) {
                std::istringstream w(line->substr(started + 16));
                std::string name, paren;
                int pid = -1;
                w >> name >> paren >> pid;
                pids_[name] = pid;
                by_pid_[pid] = name;
                cv_.notify_all();
                continue;
            }
            const auto exited = line->find(" exited with ");
            if (exited != std::string::npos) {
                // The pid that ended is the one last started under that name.
                for (const auto& s : kServices) {
                    if (line->find(": " + s + " exited") == std::string::npos) continue;
                    const int pid = pids_.count(s) ? pids_[s] : -1;
                    if (std::find(injected_.begin(), injected_.end(), pid) == injected_.end()) unexpected_.push_back(*line);
                }
            }
        }
    }

    fs::path source_, work_, library_;
    int max_restarts_;
    std::vector<std::string> env_;
    int trials_ = 0;
    std::string saved_, library_error_, refused_write_;
    std::unique_ptr<bus::Participant> participant_;
    std::optional<bus::Publisher<msg::TaskRequest>> requests_;
    std::optional<bus::Publisher<msg::ProgramCommand>> program_commands_;
    std::optional<bus::Subscriber<msg::RobotState>> states_;
    std::optional<bus::Subscriber<msg::ArbitrationStatus>> statuses_;
    std::optional<bus::Subscriber<msg::Program>> library_sub_;
    std::optional<bus::Subscriber<msg::PrimitiveStatus>> primitive_statuses_;
    std::unique_ptr<testing::Process> up_;
    std::thread reader_;

    std::mutex m_;
    std::condition_variable cv_;
    std::optional<Clock::time_point> last_state_, last_status_, stopped_at_, deadman_at_;
    bool moving_ = false, running_ = false, have_program_ = false;
    std::vector<std::string> completed_;
    std::map<std::string, int> pids_;
    std::map<int, std::string> by_pid_;
    std::vector<int> injected_;
    std::vector<std::string> unexpected_;
    std::string log_;
};

}  // namespace pbi::faults
