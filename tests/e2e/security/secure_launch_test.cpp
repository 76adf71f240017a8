// Thesis scenario 1 under the secure deployment, deploy/secure.launch: every service with
// its own DDS-Security identity, from a lab PKI that make-lab-pki.sh makes in a temporary
// directory. One launch, checked two ways:
//  - every line of secure.launch starts, none of its services dies on the way, and the
//    run ends as tests/e2e/scenario1's does (scenario1_checks.hpp: the stored program, the
//    arbiter's decisions, the bump, where the robot ends);
//  - then, with the person resting (pbi-user --stay), a participant without a certificate
//    on the same domain and partition publishes a Goto task request and a Goto primitive
//    command: it matches no reader, the arbiter decides nothing on them and the robot's
//    true pose does not change. The same request from the GUI's identity then moves the
//    robot, so the robot was there to be moved.
// The test's own participant has the operator's identity (cli: reads every topic): without
// one it would see nothing of the secured bus.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <pbi_idl/parameters.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "bus/bus.hpp"
#include "e2e_run.hpp"
#include "messages.hpp"
#include "process.hpp"
#include "scenario1_checks.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kSource = PBI_SOURCE_DIR;
const std::string kRobot = "cye";  // deploy/robot.yaml
// Where the participant without a certificate, and after it the GUI's identity, send the
// robot: 1.3 m straight on from where scenario 1 leaves it (3.2, 0.2), over open floor
// between the lab's two boxes (deploy/worlds/lab.world).
constexpr double kTargetX = 4.5, kTargetY = 0.2;

// The variables that give a process identity `id` of the lab PKI in `pki`
// (make-lab-pki.sh's profiles; the build's vendor reads its own).
std::vector<std::string> identity(const fs::path& pki, const std::string& id)
{
    return {"FASTRTPS_DEFAULT_PROFILES_FILE=" + (pki / "fastdds" / (id + ".xml")).string(),
            "CYCLONEDDS_URI=file://" + (pki / "cyclone" / (id + ".xml")).string()};
}

// deploy/secure.launch line for line (so the log's "secure.launch:N" are its line
// numbers), with one change: pbi-display on a free port. deploy/display.yaml's 8080
// belongs to whatever else runs on this machine (the main job, a parallel test), and a
// display that cannot listen is restarted until pbi up gives up on the whole run.
// Returns how many services it starts, or -1 when it has no pbi-display line to change.
int write_secure_launch(const fs::path& to)
{
    std::ifstream in(kSource + "/deploy/secure.launch");
    std::ofstream out(to);
    int services = 0;
    bool display = false;
    for (std::string line; std::getline(in, line);) {
        std::string code = line.substr(0, line.find('#'));
        code.erase(code.find_last_not_of(" \t") + 1);
        if (code.empty()) {
            out << line << '\n';
            continue;
        }
        ++services;
        if (code.find(" pbi-display ") != std::string::npos) {
            code += " --port 0";
            display = true;
        }
        out << code << '\n';
    }
    return display ? services : -1;
}

// `pbi up LAUNCH` from the source tree, its output read on a thread of its own for as long
// as it runs: the services go on logging after the person is done, and a full pipe would
// stall them.
class Up {
public:
    Up(const fs::path& launch, std::vector<std::string> env)
        : process_({"/bin/sh", "-c", "cd " + kSource + " && exec " + bin_dir() + "/pbi up " + launch.string() + " 2>&1"},
                   std::move(env)),
          reader_([this] { read(); })
    {
    }
    ~Up() { stop(); }
    Up(const Up&) = delete;
    Up& operator=(const Up&) = delete;

    // True once the person has printed DONE; false if pbi up ended first or at the timeout.
    bool wait_for_done(std::chrono::seconds timeout)
    {
        std::unique_lock lock(m_);
        cv_.wait_for(lock, timeout, [&] { return done_ || ended_; });
        return done_;
    }
    bool ended() const
    {
        std::lock_guard lock(m_);
        return ended_;
    }
    // Stops every service as Ctrl-C does; pbi up's exit code, nullopt if it hung.
    std::optional<int> stop()
    {
        if (!stopped_) {
            stopped_ = true;
            process_.signal(SIGINT);
            code_ = process_.wait(30s);
            if (reader_.joinable()) reader_.join();
        }
        return code_;
    }
    std::string log() const
    {
        std::lock_guard lock(m_);
        return log_;
    }
    std::string steps() const
    {
        std::lock_guard lock(m_);
        return steps_;
    }
    // The end of the log, for a failure message.
    std::string tail(std::size_t n = 6000) const
    {
        const std::string all = log();
        return all.substr(all.size() > n ? all.size() - n : 0);
    }

private:
    void read()
    {
        while (auto line = process_.read_line(600s)) {
            std::lock_guard lock(m_);
            log_ += *line + "\n";
            if (line->rfind("STEP ", 0) == 0) steps_ += *line + "\n";
            if (*line == "DONE") {
                done_ = true;
                cv_.notify_all();
            }
        }
        std::lock_guard lock(m_);
        ended_ = true;
        cv_.notify_all();
    }

    Process process_;
    mutable std::mutex m_;
    std::condition_variable cv_;
    std::string log_;    // guarded by m_
    std::string steps_;  // guarded by m_
    bool done_ = false;  // guarded by m_
    bool ended_ = false;  // guarded by m_: pbi up's output closed
    bool stopped_ = false;
    std::optional<int> code_;
    std::thread reader_;  // last: started once the rest exists
};

// The lines of `log` that contain `text`.
std::vector<std::string> lines_with(const std::string& log, const std::string& text)
{
    std::vector<std::string> found;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);) {
        if (line.find(text) != std::string::npos) found.push_back(line);
    }
    return found;
}

std::string joined(const std::vector<std::string>& lines)
{
    std::string all;
    for (const auto& l : lines) all += l + "\n";
    return all;
}

// A sample as `pbi topic pub` takes it, without the stamp, which pub then sets to now.
template <class T>
std::string pub_json(const T& sample)
{
    auto j = msg::to_json(sample);
    j.erase("stamp");
    return j.dump();
}

msg::PrimitiveCall goto_target() { return msg::primitive_call("Goto", {msg::point_parameter("position", kTargetX, kTargetY)}); }

msg::TaskRequest goto_request(const std::string& id)
{
    return task_request(id, "Goto")
        .robot(kRobot)
        .priority(5)  // a Goto clicked in the GUI (deploy/display.yaml priority.medium)
        .primitives({goto_target()})
        .postcondition("position")
        .source("secure-launch-test");
}

msg::PrimitiveCommand goto_command(const std::string& id) { return primitive_command(id, goto_target(), kRobot, id); }

// `pbi topic pub TOPIC JSON ARGS...` with `env`: its exit code and everything it printed
// (stderr too: whether it found a subscriber).
std::pair<std::optional<int>, std::string> pub(const std::string& topic, const std::string& json,
                                               std::vector<std::string> env, const std::vector<std::string>& args)
{
    std::vector<std::string> argv{"/bin/sh", "-c", "exec \"$@\" 2>&1", "sh", bin_dir() + "/pbi", "topic", "pub", topic, json};
    argv.insert(argv.end(), args.begin(), args.end());
    Process p(std::move(argv), std::move(env));
    std::string said;
    while (auto line = p.read_line(60s)) said += *line + "\n";
    return {p.wait(30s), said};
}

double distance(const msg::Pose2& a, const msg::Pose2& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

TEST(SecureLaunch, Scenario1EndsAsThePlainOneAndAnUnsecuredParticipantCannotMoveTheRobot)
{
    const fs::path dir = fs::temp_directory_path() / ("pbi-secure-launch-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path pki = dir / "pki";
    {
        Process make({"/bin/sh", kSource + "/deploy/dds/secure/make-lab-pki.sh", pki.string()});
        while (make.read_line(60s)) {
        }
        ASSERT_EQ(make.wait(60s), std::optional<int>(0)) << "make-lab-pki.sh " << pki << " failed";
    }
    const fs::path launch = dir / "secure.launch";
    const int services = write_secure_launch(launch);
    ASSERT_GT(services, 0) << "deploy/secure.launch has no pbi-display line to give a free port";
    // pbi-interpret's library (secure.launch names none: $XDG_DATA_HOME/pbi/programs.pb).
    const fs::path data = dir / "data";
    const fs::path library = data / "pbi" / "programs.pb";
    // The participant without a certificate: the vendor over UDP only, as the secure
    // profiles (on Cyclone DDS with their fixed RTPS ports), no security.
    const fs::path cyclone_plain = dir / "cyclone-plain.xml";
    std::ofstream(cyclone_plain) << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Discovery>"
                                    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>"
                                    "</Discovery></Domain></CycloneDDS>\n";
    const std::string part = unique_partition();
    ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);
    const std::vector<std::string> plain{part, "FASTRTPS_DEFAULT_PROFILES_FILE=" + kSource + "/deploy/dds/fastdds-udp.xml",
                                         "CYCLONEDDS_URI=file://" + cyclone_plain.string()};

    // The test's participant as the operator; set before it joins (both vendors read the
    // variable when the first participant is made). The services' own lines set theirs.
    for (const auto& var : identity(pki, "cli")) {
        const auto eq = var.find('=');
        ::setenv(var.substr(0, eq).c_str(), var.substr(eq + 1).c_str(), 1);
    }
    bus::Participant participant(bus::BusConfig::from_env("secure-launch-test"));
    scenario1::Observer observer(participant);
    e2e::TruthObserver truth(participant);
    e2e::DecisionObserver decisions(participant);

    Up up(launch, {part, "PBI_SECURE_DIR=" + pki.string(), "XDG_DATA_HOME=" + data.string()});
    ASSERT_TRUE(up.wait_for_done(300s)) << "the person did not finish scenario 1 within 300 s ("
                                        << (up.ended() ? "pbi up ended" : "pbi up still runs") << "):\n"
                                        << up.steps() << up.tail() << "\nthe arbiter's decisions as the test saw them:\n"
                                        << e2e::DecisionObserver::trace(decisions.decisions(kRobot))
                                        << "the robot's true pose changed " << truth.samples(kRobot).size() << " times";

    // 1. As the plain scenario 1 ends.
    ASSERT_TRUE(observer.robot_seen()) << "the test's participant (cli identity) saw no RobotState on the secured bus";
    observer.expect_scenario1(library);

    // 2. A participant without a certificate asks for a Goto and commands one directly.
    const auto rest = truth.last(kRobot);
    ASSERT_TRUE(rest) << "no pbi/sim/truth from '" << kRobot << "'";
    const auto state = decisions.state(kRobot);
    ASSERT_TRUE(state);
    ASSERT_EQ(state->active_primitive(), "") << "the robot should rest after the person's last step";
    const auto before = std::chrono::steady_clock::now();
    // Each waits 4 s for a reader, then publishes anyway: 20 samples at 10 Hz.
    const std::vector<std::string> burst{"-n", "20", "--rate", "10", "--wait", "4"};
    const std::string request_said = pub("pbi/task/request", pub_json(goto_request("stranger-request")), plain, burst).second;
    const std::string command_said =
        pub("pbi/primitive/command", pub_json(goto_command("stranger-command")), plain, burst).second;
    EXPECT_NE(request_said.find("fewer than 1 subscriber(s)"), std::string::npos)
        << "the participant without a certificate should match no reader of pbi/task/request; pbi topic pub said:\n"
        << request_said;
    EXPECT_NE(command_said.find("fewer than 1 subscriber(s)"), std::string::npos)
        << "the participant without a certificate should match no reader of pbi/primitive/command; pbi topic pub said:\n"
        << command_said;
    // What does not happen cannot be waited for: a fixed window after the last sample. A
    // request that got through would have moved the robot by centimetres well within it
    // (the arbiter decides at once, the robot accelerates at 1 m/s^2).
    std::this_thread::sleep_for(3s);
    double moved = 0;
    for (const auto& s : truth.samples(kRobot)) {
        if (s.received > before) moved = std::max(moved, distance(s.truth.pose(), rest->pose()));
    }
    EXPECT_LT(moved, 0.01) << "the robot moved " << moved << " m from (" << rest->pose().x() << ", " << rest->pose().y()
                           << ") while a participant without a certificate sent it to (" << kTargetX << ", " << kTargetY
                           << "); expected it to stay";
    std::vector<msg::ArbitrationStatus> on_stranger;
    for (const auto& d : decisions.decisions(kRobot)) {
        if (d.last_request_id().rfind("stranger-", 0) == 0) on_stranger.push_back(d);
    }
    EXPECT_TRUE(on_stranger.empty()) << "expected the arbiter to decide nothing on the requests of the participant "
                                        "without a certificate, saw:\n"
                                     << e2e::DecisionObserver::trace(on_stranger);

    // The same request from the GUI's identity does move it: the robot could be moved.
    auto truths = participant.subscriber(bus::topics::kSimTruth);
    ASSERT_TRUE(truths.wait_for_matched(1, 30s)) << "the test's pull reader of pbi/sim/truth matched no writer";
    const auto [gui_code, gui_said] =
        pub("pbi/task/request", pub_json(goto_request("gui-request")), identity(pki, "display"), {"--wait", "30"});
    ASSERT_EQ(gui_code, std::optional<int>(0)) << "pbi topic pub as the display identity:\n" << gui_said;
    double gui_moved = 0;
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (gui_moved < 0.3 && std::chrono::steady_clock::now() < deadline) {
        const auto s = truths.wait_for_sample(deadline - std::chrono::steady_clock::now());
        if (s && s->robot_id() == kRobot) gui_moved = std::max(gui_moved, distance(s->pose(), rest->pose()));
    }
    EXPECT_GE(gui_moved, 0.3) << "the GUI identity's Goto to (" << kTargetX << ", " << kTargetY << ") moved the robot only "
                              << gui_moved << " m within 30 s; expected at least 0.3 m\n"
                              << e2e::DecisionObserver::trace(decisions.decisions(kRobot));

    // Every line of secure.launch ran under its identity for the whole run.
    EXPECT_EQ(up.stop(), std::optional<int>(0)) << "pbi up did not stop cleanly on SIGINT:\n" << up.tail();
    const std::string log = up.log();
    const auto started = lines_with(log, "pbi up: started ");
    EXPECT_EQ(started.size(), static_cast<std::size_t>(services))
        << "expected each of the " << services << " services of deploy/secure.launch to start once, saw:\n"
        << joined(started) << joined(lines_with(log, "not built"));
    const auto died = lines_with(log, " exited with ");
    EXPECT_TRUE(died.empty()) << "expected no service of deploy/secure.launch to die during the run, saw:\n" << joined(died);
    if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace pbi::testing
