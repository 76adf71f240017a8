// In real headless chromium (two browser contexts, each its own
// WebSocket client) against pbi-display, pbi-robot and pbi-arbiter running as processes:
// both show the robot moving and arriving after one clicks Goto; a suggestion published
// here appears with its ghost in both (and a trellis as its plot), Decline in one clears it in both, Accept answers
// it and runs the remainder; the iconic editor's Save sends the ProgramCommand (and, once
// pbi-interpret is built, the program appears in the library, and leaves every page when
// `pbi program delete` deletes it). The node script
// (js/browser.js) waits on page conditions; this side checks what went out on the bus.
// Screenshots are written to the test's directory under the system temp dir and their
// paths printed ("SHOT ...").
#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <pbi_idl/parameters.hpp>

#include "bus/bus.hpp"
#include "capability.hpp"
#include "process.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class Browser : public ::testing::Test {
protected:
    void SetUp() override
    {
        PBI_REQUIRE_CAPABILITY(fs::exists("/usr/bin/chromium")) << "no /usr/bin/chromium: run deploy/install-deps.sh";
        PBI_REQUIRE_CAPABILITY(fs::exists(fs::path(PBI_DISPLAY_JS_DIR) / "node_modules" / "playwright-core"))
            << "no playwright-core in " << PBI_DISPLAY_JS_DIR << ": run deploy/install-deps.sh";
        const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        dir_ = fs::temp_directory_path() / ("pbi-display-test-" + std::to_string(::getpid()) + "-" + name);
        fs::create_directories(dir_);
        std::ofstream(dir_ / "test.world") << "room -1 -2 4 2\nbox 2.6 -1.2 3.0 -0.8\n";
        std::ofstream(dir_ / "robot.yaml") << "robot_id: cye\nworld: test.world\ntime_scale: 2\nlog_level: warn\n"
                                              "map:\n  extent: [-1.5, -2.5, 4.5, 2.5]\n";
        std::ofstream(dir_ / "display.yaml") << "address: 127.0.0.1\nport: 0\nrun_accepted: true\nlog_level: info\n";
        if (name.find("Token") != std::string::npos) {  // the display has an access token
            std::ofstream(dir_ / "display.token") << kToken << "\n";
            std::ofstream(dir_ / "display.yaml", std::ios::app) << "access_token_file: " << (dir_ / "display.token").string() << "\n";
        }
        const std::string part = unique_partition();
        env_ = {part};
        ::setenv("PBI_PARTITION", part.substr(part.find('=') + 1).c_str(), 1);

        participant_ = std::make_unique<bus::Participant>(bus::BusConfig::from_env("display-browser-test"));
        requests_.emplace(participant_->subscriber(bus::topics::kTaskRequest, [this](const msg::TaskRequest& s, const bus::SampleInfo&) {
            std::lock_guard lock(m_);
            requests_log_.push_back(s);
            cv_.notify_all();
        }));
        programs_.emplace(participant_->subscriber(bus::topics::kProgramCommand, [this](const msg::ProgramCommand& s, const bus::SampleInfo&) {
            std::lock_guard lock(m_);
            program_log_.push_back(s);
            cv_.notify_all();
        }));
        responses_.emplace(participant_->subscriber(bus::topics::kSuggestionResponse,
                                                    [this](const msg::SuggestionResponse& s, const bus::SampleInfo&) {
                                                        std::lock_guard lock(m_);
                                                        response_log_.push_back(s);
                                                        cv_.notify_all();
                                                    }));
        states_.emplace(participant_->subscriber(bus::topics::kRobotState, [this](const msg::RobotState& s, const bus::SampleInfo&) {
            std::lock_guard lock(m_);
            state_ = s;
            cv_.notify_all();
        }));
        suggestion_.emplace(participant_->publisher(bus::topics::kSuggestion));
        trellis_.emplace(participant_->publisher(bus::topics::kTrellis));

        robot_ = std::make_unique<Process>(std::vector<std::string>{bin_dir() + "/pbi-robot", "--config", (dir_ / "robot.yaml").string()}, env_);
        arbiter_ = std::make_unique<Process>(std::vector<std::string>{bin_dir() + "/pbi-arbiter", "--log-level", "warn"}, env_);
        display_ = std::make_unique<Process>(
            std::vector<std::string>{bin_dir() + "/pbi-display", "--config", (dir_ / "display.yaml").string()}, env_);
        auto line = display_->wait_for_line("http://", 30s);
        ASSERT_TRUE(line) << "pbi-display printed no URL";
        url_ = line->substr(line->find("http://"));
        std::cout << "pbi-display at " << url_ << std::endl;
        // The robot is on the bus before any browser looks for it (a failure after this
        // point is the display's or the page's).
        std::unique_lock lock(m_);
        ASSERT_TRUE(cv_.wait_for(lock, 60s, [&] { return state_.stamp() != 0; })) << "no RobotState from pbi-robot";
    }

    void TearDown() override
    {
        node_.reset();
        display_.reset();
        arbiter_.reset();
        robot_.reset();
        requests_.reset();
        programs_.reset();
        responses_.reset();
        states_.reset();
        suggestion_.reset();
        trellis_.reset();
        participant_.reset();
    }

    void start_node(const std::string& scenario, const std::string& token = "")
    {
        node_ = std::make_unique<Process>(
            std::vector<std::string>{"/usr/bin/env", "node", std::string(PBI_DISPLAY_JS_DIR) + "/browser.js", url_, dir_.string(), scenario,
                                     token},
            env_);
    }
    static constexpr const char* kToken = "lab-token-0123456789abcdef";

    // The node script's next line starting with `prefix` (every line is echoed); fails the
    // test on FAIL or at the deadline.
    std::string expect(const std::string& prefix, std::chrono::milliseconds timeout = 120s)
    {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (std::chrono::steady_clock::now() < end) {
            auto l = node_->read_line(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()));
            if (!l) {
                break;
            }
            std::cout << "browser: " << *l << std::endl;
            if (l->starts_with("CLIENT ")) {
                clients_[l->substr(7, 1)] = l->substr(9);
            }
            if (l->starts_with("FAIL")) {
                ADD_FAILURE() << *l;
                return "";
            }
            if (l->starts_with(prefix)) {
                return *l;
            }
        }
        ADD_FAILURE() << "the browser script never printed " << prefix;
        return "";
    }

    template <class T, class P>
    std::optional<T> wait_for(std::vector<T>& log, P pred, std::chrono::milliseconds timeout = 30s)
    {
        std::unique_lock lock(m_);
        std::optional<T> found;
        cv_.wait_for(lock, timeout, [&] {
            for (const auto& s : log) {
                if (pred(s)) {
                    found = s;
                    return true;
                }
            }
            return false;
        });
        return found;
    }

    bool robot_near(double x, double y, double tol, std::chrono::milliseconds timeout)
    {
        std::unique_lock lock(m_);
        return cv_.wait_for(lock, timeout, [&] { return std::hypot(state_.pose().x() - x, state_.pose().y() - y) < tol; });
    }

    // With candidates (name, x, y) after the first, which is the suggestion's own program.
    void publish_suggestion(const std::string& id, double x, double y,
                            const std::vector<std::tuple<std::string, double, double>>& others = {})
    {
        msg::Suggestion s;
        s.robot_id("cye");
        s.suggestion_id(id);
        s.stamp(1);
        s.program_name("one");
        s.state(1);
        s.confidence(0.9);
        s.remaining({msg::primitive_call("Goto", {msg::point_parameter("position", x, y)})});
        if (!others.empty()) {
            msg::SuggestionCandidate first;
            first.program_name(s.program_name());
            first.state(s.state());
            first.confidence(0.5);
            first.remaining(s.remaining());
            s.candidates().push_back(first);
        }
        for (const auto& [name, cx, cy] : others) {
            msg::SuggestionCandidate c;
            c.program_name(name);
            c.state(1);
            c.confidence(0.4);
            c.remaining({msg::primitive_call("Goto", {msg::point_parameter("position", cx, cy)})});
            s.candidates().push_back(c);
        }
        ASSERT_TRUE(suggestion_->write(s));
    }

    fs::path dir_;
    std::vector<std::string> env_;
    std::string url_;
    std::map<std::string, std::string> clients_;
    std::unique_ptr<bus::Participant> participant_;
    std::optional<bus::Subscriber<msg::TaskRequest>> requests_;
    std::optional<bus::Subscriber<msg::ProgramCommand>> programs_;
    std::optional<bus::Subscriber<msg::SuggestionResponse>> responses_;
    std::optional<bus::Subscriber<msg::RobotState>> states_;
    std::optional<bus::Publisher<msg::Suggestion>> suggestion_;
    std::optional<bus::Publisher<msg::IntentionTrellis>> trellis_;
    std::unique_ptr<Process> robot_, arbiter_, display_, node_;
    std::mutex m_;
    std::condition_variable cv_;
    std::vector<msg::TaskRequest> requests_log_;
    std::vector<msg::ProgramCommand> program_log_;
    std::vector<msg::SuggestionResponse> response_log_;
    msg::RobotState state_;
};

double px(const msg::PrimitiveCall& c) { return c.parameters().at(0).points().at(0).x(); }
double py(const msg::PrimitiveCall& c) { return c.parameters().at(0).points().at(0).y(); }

TEST_F(Browser, TwoBrowsersSeeTheRobotMoveAndArriveAfterAGotoClick)
{
    start_node("move");
    expect("CLIENT a");
    expect("CLIENT b");
    const std::string path = expect("PATH");
    EXPECT_GT(std::atoi(path.substr(std::min<std::size_t>(5, path.size())).c_str()), 0)
        << "the page drew no planned path (pbi/robot/path from pbi-robot)";
    auto go = wait_for(requests_log_, [](const msg::TaskRequest& q) { return q.task() == "Goto"; });
    ASSERT_TRUE(go) << "no Goto TaskRequest from the click";
    EXPECT_EQ(go->source(), "gui");
    EXPECT_EQ(go->priority(), 5);
    ASSERT_EQ(go->primitives().size(), 1u);
    // The click was at (1.5, 0.8) on the map: within a pixel or two of it.
    EXPECT_NEAR(px(go->primitives()[0]), 1.5, 0.05);
    EXPECT_NEAR(py(go->primitives()[0]), 0.8, 0.05);
    EXPECT_NE(go->request_id().find(clients_["a"]), std::string::npos) << go->request_id();
    expect("ARRIVED");
    EXPECT_TRUE(robot_near(1.5, 0.8, 0.15, 5s)) << "the bus disagrees with the pages";
    expect("CONTROLS");
    auto move = wait_for(requests_log_, [](const msg::TaskRequest& q) { return q.task() == "Move"; });
    ASSERT_TRUE(move);
    EXPECT_EQ(move->primitives().at(0).primitive(), "Move");
    EXPECT_EQ(move->source(), "gui");
    auto stop = wait_for(requests_log_, [](const msg::TaskRequest& q) { return q.task() == "Stop"; });
    ASSERT_TRUE(stop);
    EXPECT_EQ(stop->priority(), 10);
    EXPECT_NE(stop->request_id().find(clients_["b"]), std::string::npos);
    expect("DONE");
}

TEST_F(Browser, ASuggestionShowsItsGhostDeclineClearsItEverywhereAcceptRunsItAndACandidateCanBePicked)
{
    start_node("suggestion");
    expect("READY suggestion-1");
    for (unsigned f = 0; f < 10; ++f) {  // a sensor stream: several frames, any one will do
        msg::IntentionTrellis t;
        t.robot_id("cye");
        t.frame(f);
        t.state_labels({"s00", "one/0", "one/1", "two/0"});
        t.scores({-5.0, -3.0, -1.0 + 0.1 * f, -9.0});
        t.best_state("one/1");
        ASSERT_TRUE(trellis_->write(t));
    }
    publish_suggestion("s1", 1.0, 1.0);
    node_->write("s1\n");
    expect("SHOWN s1");
    expect("TRELLIS");
    expect("CLEARED s1");
    auto declined = wait_for(response_log_, [](const msg::SuggestionResponse& r) { return r.suggestion_id() == "s1"; });
    ASSERT_TRUE(declined);
    EXPECT_EQ(declined->answer(), msg::SUGGESTION_DECLINE);
    EXPECT_EQ(declined->responder(), clients_["b"]);
    EXPECT_TRUE(wait_for(requests_log_, [](const msg::TaskRequest&) { return true; }, 500ms) == std::nullopt)
        << "declining sent a task";

    expect("READY suggestion-2");
    publish_suggestion("s2", 0.5, -0.5);
    node_->write("s2\n");
    expect("ACCEPTED s2");
    auto accepted = wait_for(response_log_, [](const msg::SuggestionResponse& r) { return r.suggestion_id() == "s2"; });
    ASSERT_TRUE(accepted);
    EXPECT_EQ(accepted->answer(), msg::SUGGESTION_ACCEPT);
    EXPECT_EQ(accepted->responder(), clients_["a"]);
    auto run = wait_for(requests_log_, [](const msg::TaskRequest& q) { return q.source() == "suggestion"; });
    ASSERT_TRUE(run) << "Accept ran nothing (run_accepted is on in this test)";
    ASSERT_EQ(run->primitives().size(), 1u);
    EXPECT_NEAR(px(run->primitives()[0]), 0.5, 1e-9);
    expect("RAN");
    EXPECT_TRUE(robot_near(0.5, -0.5, 0.15, 5s));

    // "one or three?": the browser picks three, whose rest runs.
    expect("READY suggestion-3");
    publish_suggestion("s3", 0.5, -0.5, {{"three", 1.0, 0.0}});
    node_->write("s3\n");
    expect("PICKED s3");
    auto picked = wait_for(response_log_, [](const msg::SuggestionResponse& r) { return r.suggestion_id() == "s3"; });
    ASSERT_TRUE(picked);
    EXPECT_EQ(picked->answer(), msg::SUGGESTION_ACCEPT);
    EXPECT_EQ(picked->program_name(), "three");
    auto third = wait_for(requests_log_, [](const msg::TaskRequest& q) { return q.task() == "Suggestion three"; });
    ASSERT_TRUE(third) << "picking three ran nothing";
    EXPECT_NEAR(px(third->primitives()[0]), 1.0, 1e-9);
    EXPECT_TRUE(robot_near(1.0, 0.0, 0.15, 5s));
    expect("DONE");
}

TEST_F(Browser, TheIconicEditorSavesAProgram)
{
    const fs::path interpret = fs::path(bin_dir()) / "pbi-interpret";
    const fs::path interpret_cfg = fs::path(PBI_SOURCE_DIR) / "deploy" / "interpret.yaml";
    std::unique_ptr<Process> interp;
    if (fs::exists(interpret) && fs::exists(interpret_cfg)) {
        interp = std::make_unique<Process>(std::vector<std::string>{interpret.string(), "--config", interpret_cfg.string(),
                                                                    "--library", (dir_ / "programs.pb").string(),
                                                                    "--log-level", "warn"},
                                           env_);
    }
    start_node("editor");
    expect("SAVED");
    auto saved = wait_for(program_log_, [](const msg::ProgramCommand& c) { return c.target().name() == "gui-test"; });
    ASSERT_TRUE(saved) << "no ProgramCommand from the editor";
    EXPECT_EQ(saved->action(), msg::PROGRAM_SAVE);
    EXPECT_EQ(saved->source(), "gui");
    const auto& p = saved->target().primitives();
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(p[0].primitive(), "Goto");
    EXPECT_NEAR(px(p[0]), 1.0, 0.05);
    EXPECT_NEAR(py(p[0]), 1.0, 0.05);
    EXPECT_EQ(p[1].primitive(), "Goto");
    EXPECT_NEAR(px(p[1]), 2.0, 0.05);
    EXPECT_NEAR(py(p[1]), -0.5, 0.05);
    EXPECT_EQ(p[2].primitive(), "Vacuum");
    EXPECT_EQ(p[2].parameters().at(0).word(), "on");
    expect("READY library");
    if (interp) {
        node_->write("check-library\n");
        expect("LISTED");  // both browsers show it in the library
        Process list({bin_dir() + "/pbi", "program", "list"}, env_);
        EXPECT_TRUE(list.wait_for_line("gui-test", 20s)) << "pbi program list does not name gui-test";
        EXPECT_EQ(list.wait(20s), 0);
    } else {
        std::cout << "pbi-interpret not built: the library check is left out" << std::endl;
        node_->write("skip\n");
    }
    expect("LATE");  // a third browser, opened now, shows the robot, its map (and the program)
    if (interp) {
        Process remove({bin_dir() + "/pbi", "program", "delete", "gui-test"}, env_);
        EXPECT_EQ(remove.wait(20s), 0) << "pbi program delete gui-test";
        node_->write("check-deleted\n");
        expect("UNLISTED");  // the three pages drop the deleted program
    }
    expect("DONE");
}

TEST_F(Browser, WithAnAccessTokenOnlyTheBrowserThatHasItCommands)
{
    // Browser a opened the page as /?token=..., b did not.
    start_node("token", kToken);
    expect("CLIENT a");
    expect("CLIENT b");
    expect("REFUSED");
    expect("ARRIVED");
    expect("DONE");
    std::lock_guard lock(m_);
    int gotos = 0;
    for (const auto& q : requests_log_) {
        EXPECT_EQ(q.request_id().find(clients_["b"]), std::string::npos) << "b commanded without the token: " << q.request_id();
        if (q.task() == "Goto") {
            ++gotos;
            EXPECT_NE(q.request_id().find(clients_["a"]), std::string::npos) << q.request_id();
        }
    }
    EXPECT_EQ(gotos, 1);
}

}  // namespace
}  // namespace pbi::testing
