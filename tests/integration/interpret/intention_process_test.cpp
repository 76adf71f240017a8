// pbi-interpret's intention recognition in the running system, as its own
// process, with the real pbi-arbiter and pbi-robot (time_scale 4). A program of three
// Gotos is stored (ProgramCommand SAVE) and executed once (TaskRequest EXECUTE_PROGRAM),
// which builds its model; the robot goes home; then the first part of the program is
// driven by plain Goto TaskRequests, as a user pointing would. The right Suggestion must
// arrive (program, state, the remaining primitives), the trellis is published, ACCEPT
// (the words "yes") makes the robot run the rest to the program's last point, DECLINE
// (from a GUI) suppresses it, and
// the model survives a restart of pbi-interpret (saved next to the library).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "bus/matches.hpp"
#include "matched.hpp"
#include "messages.hpp"
#include "reader_log.hpp"
#include "robot_watch.hpp"
#include "service_command.hpp"
#include "service_rig.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// The program: three Gotos around the room (home is 0 0).
const std::vector<std::pair<double, double>> kPoints = {{1.6, 1.3}, {3.6, -1.2}, {5.2, 1.0}};

msg::PrimitiveCall go(std::pair<double, double> p) { return msg::primitive_call("Goto", {msg::point_parameter("position", p.first, p.second)}); }

msg::Point3 target(const msg::PrimitiveCall& c)
{
    for (const auto& p : c.parameters()) {
        if (p.name() == "position" && !p.points().empty()) {
            return p.points()[0];
        }
    }
    return {};
}

class IntentionProcess : public ::testing::Test {
protected:
    void start_interpret()
    {
        interpret_ = &rig_.start("pbi-interpret", {"--config", config_});
        ASSERT_TRUE(all_matched(1, 20s, commands_, responses_, speech_, suggestions_.reader, trellis_.reader));
        // pbi-interpret hears the robot and the arbiter: each pair matched on both sides, so
        // the first primitive status (volatile) is not lost.
        if (robot_) {
            ASSERT_TRUE(matches_.wait_for_pair(bus::topics::kRobotState.name, "pbi-robot", "pbi-interpret", 20s));
            ASSERT_TRUE(matches_.wait_for_pair(bus::topics::kPrimitiveStatus.name, "pbi-robot", "pbi-interpret", 20s));
        }
        if (arbiter_) {
            ASSERT_TRUE(matches_.wait_for_pair(bus::topics::kTaskStatus.name, "pbi-arbiter", "pbi-interpret", 20s));
        }
    }
    void start_all()
    {
        rig_.write("test.world", "room -0.6 -2.5 6.4 2.5\n");
        const std::string robot =
            rig_.write("robot.yaml", "world: test.world\ntime_scale: 4\nlog_level: warn\nmap:\n  extent: [-1, -3, 7, 3]\n");
        const std::string arbiter = rig_.write("arbiter.yaml", "policy: " + ServiceRig::deploy("arbitration-policy.yaml") +
                                                                   "\nheartbeat_period: 0.1\nlog_level: warn\n");
        robot_ = &rig_.start("pbi-robot", {"--config", robot});
        arbiter_ = &rig_.start("pbi-arbiter", {"--config", arbiter});
        ASSERT_NO_FATAL_FAILURE(start_interpret());
        ASSERT_TRUE(statuses_.wait([](const msg::ArbitrationStatus& s) { return s.robot_id() == "cye"; }, 30s))
            << "no ArbitrationStatus: the arbiter does not know the robot";
        // The test's requests reach the arbiter (and the test's own reader of them).
        ASSERT_TRUE(requests_.wait_for_matched(2, 20s));
    }

    msg::TaskRequest send(msg::TaskAction action, const std::string& task, std::vector<msg::PrimitiveCall> prims,
                          const std::string& program = "", int priority = 5)
    {
        msg::TaskRequest q =
            task_request("test-" + std::to_string(++seq_), task).action(action).priority(priority).primitives(prims).program(program);
        q.stamp(now_ns());
        EXPECT_TRUE(requests_.write(q));
        return q;
    }
    // Asks the arbiter to run `program` once it knows it, and returns that request's id. The
    // program and the request come by different topics, and a save waits for the arbiter's
    // acknowledgment only when its library reader is matched, and then for the middleware's,
    // which can come before the arbiter has read the sample: on Cyclone DDS the arbiter
    // decided on a request sent after it first ("no program").
    std::string execute_program(const std::string& program)
    {
        for (int attempt = 0; attempt < 20; ++attempt) {
            const auto q = send(msg::TASK_EXECUTE_PROGRAM, "ExecuteProgram", {}, program, 3);
            const auto s = statuses_.wait([&](const msg::ArbitrationStatus& x) { return x.last_request_id() == q.request_id(); },
                                          10s);
            if (!s || s->last_outcome() != msg::ARBITRATION_REJECT ||
                s->last_reason().rfind("no program '" + program + "'", 0) != 0) {
                return q.request_id();
            }
        }
        ADD_FAILURE() << "the arbiter never knew program " << program;
        return "";
    }
    bool completes(const std::string& id, std::chrono::milliseconds timeout = 60s)
    {
        return statuses_
            .wait([&](const msg::ArbitrationStatus& s) {
                return s.last_request_id() == id && s.last_outcome() == msg::ARBITRATION_COMPLETE;
            }, timeout)
            .has_value();
    }
    // Stores the program and runs it once; its model is then saved next to the library.
    void teach()
    {
        const auto save = program_save("save-tour", "tour", {go(kPoints[0]), go(kPoints[1]), go(kPoints[2])}, "mobile-vacuum");
        ASSERT_TRUE(commands_.write(save));
        // pbi-interpret reports the save once the arbiter has acknowledged the program.
        ASSERT_TRUE(interpretations_.wait([](const msg::Interpretation& i) { return i.command_id() == "save-tour"; }, 30s));
        ASSERT_TRUE(completes(execute_program("tour"))) << "the program did not run";
        const fs::path models = rig_.dir() / "programs.models.pb";
        for (int i = 0; i < 100 && !fs::exists(models); ++i) {
            std::this_thread::sleep_for(100ms);
        }
        ASSERT_TRUE(fs::exists(models)) << "no model saved next to the library";
        // No suggestion while the program itself runs.
        EXPECT_EQ(suggestions_.log.size(), 0u);
    }
    // Home, then the first Goto of the program and the start of the second, by hand.
    msg::Suggestion drive_first_part()
    {
        const auto home = send(msg::TASK_EXECUTE, "GoHome", {msg::primitive_call("GoHome", {})});
        EXPECT_TRUE(completes(home.request_id())) << "GoHome";
        suggestions_.log.skip_all();
        const auto first = send(msg::TASK_EXECUTE, "Goto", {go(kPoints[0])});
        EXPECT_TRUE(completes(first.request_id())) << "Goto 1";
        second_ = send(msg::TASK_EXECUTE, "Goto", {go(kPoints[1])}).request_id();
        const auto s = suggestions_.log.wait([](const msg::Suggestion& g) { return g.program_name() == "tour"; }, 40s);
        EXPECT_TRUE(s) << "no suggestion of program tour";
        return s ? *s : msg::Suggestion();
    }
    void check_suggestion(const msg::Suggestion& s)
    {
        EXPECT_EQ(s.robot_id(), "cye");
        EXPECT_EQ(s.program_name(), "tour");
        EXPECT_EQ(s.state(), 1u);  // the second Goto is under way
        EXPECT_GE(s.confidence(), 0.5);
        EXPECT_LE(s.confidence(), 1.0);
        ASSERT_EQ(s.remaining().size(), 2u);
        for (std::size_t k = 0; k < 2; ++k) {
            EXPECT_EQ(s.remaining()[k].primitive(), "Goto");
            EXPECT_DOUBLE_EQ(target(s.remaining()[k]).x(), kPoints[k + 1].first);
            EXPECT_DOUBLE_EQ(target(s.remaining()[k]).y(), kPoints[k + 1].second);
        }
        const auto line = interpretations_.wait(
            [](const msg::Interpretation& i) { return i.rule() == "suggestion" && i.summary().rfind("suggesting", 0) == 0; },
            5s);
        ASSERT_TRUE(line) << "no Interpretation for the suggestion";
        EXPECT_EQ(line->summary().rfind("suggesting the rest of program tour: 2 primitives from step 2", 0), 0u)
            << line->summary();
    }
    // The user says "yes": pbi-interpret's interpreter answers its own newest suggestion.
    void say_yes()
    {
        msg::SpeechEvent e = speech_event("accept", "yes", now_ns() - 400'000'000);
        e.event_id("speech-yes");
        e.source_id("test");
        ASSERT_TRUE(speech_.write(e));
    }
    void answer(const msg::Suggestion& s, msg::SuggestionAnswer a)
    {
        msg::SuggestionResponse r;
        r.robot_id("cye");
        r.suggestion_id(s.suggestion_id());
        r.stamp(now_ns());
        r.answer(a);
        r.responder("gui");
        ASSERT_TRUE(responses_.write(r));
    }

    ServiceRig rig_{"intention-process"};
    const std::string config_ = rig_.write("interpret.yaml", "semantics: " + ServiceRig::deploy("semantics.xml") +
                                                                 "\nlibrary: programs.pb\nlog_level: info\nrobots: [cye]\n"
                                                                 "intention:\n  enable: true\n  min_steps: 10\n");
    bus::MatchWatch matches_{rig_.bus()};
    // What the test hears: the logs whose readers start_interpret() proves matched first.
    ReaderLog<msg::Suggestion> suggestions_{rig_.bus(), bus::topics::kSuggestion};
    ReaderLog<msg::IntentionTrellis> trellis_{rig_.bus(), bus::topics::kTrellis};
    SampleLog<msg::Interpretation>& interpretations_ = rig_.log(bus::topics::kInterpretation);
    SampleLog<msg::TaskRequest>& sent_ = rig_.log(bus::topics::kTaskRequest);
    SampleLog<msg::ArbitrationStatus>& statuses_ = rig_.log(bus::topics::kTaskStatus);
    SampleLog<msg::RobotState>& states_ = rig_.log(bus::topics::kRobotState);
    // What it says.
    bus::Publisher<msg::ProgramCommand>& commands_ = rig_.publisher(bus::topics::kProgramCommand);
    bus::Publisher<msg::TaskRequest>& requests_ = rig_.publisher(bus::topics::kTaskRequest);
    bus::Publisher<msg::SuggestionResponse>& responses_ = rig_.publisher(bus::topics::kSuggestionResponse);
    bus::Publisher<msg::SpeechEvent>& speech_ = rig_.publisher(bus::topics::kSpeech);
    std::string second_;  // request id of the hand-driven second Goto
    int seq_ = 0;
    Process* interpret_ = nullptr;
    Process* arbiter_ = nullptr;
    Process* robot_ = nullptr;
};

TEST_F(IntentionProcess, DrivingTheFirstPartSuggestsTheRestAndAcceptRunsIt)
{
    ASSERT_NO_FATAL_FAILURE(start_all());
    ASSERT_NO_FATAL_FAILURE(teach());
    // The trellis: s00 and the program's states 0..4, at 5 Hz of robot time.
    const auto t = trellis_.log.wait([](const msg::IntentionTrellis& x) { return x.state_labels().size() == 6; }, 10s);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->robot_id(), "cye");
    EXPECT_EQ(t->state_labels(), (std::vector<std::string>{"s00", "tour/0", "tour/1", "tour/2", "tour/3", "tour/4"}));
    EXPECT_EQ(t->scores().size(), 6u);
    const auto s = drive_first_part();
    ASSERT_FALSE(s.suggestion_id().empty());
    ASSERT_NO_FATAL_FAILURE(check_suggestion(s));
    // Trellis frames follow each other, and the best state is the program's second Goto.
    const auto b = trellis_.log.wait([](const msg::IntentionTrellis& x) { return x.best_state() == "tour/2"; }, 5s);
    EXPECT_TRUE(b) << "the trellis never names tour/2 best";
    // ACCEPT by saying "yes": the rest as a low-priority task from "suggestion"; the robot
    // ends at the program's last point.
    ASSERT_NO_FATAL_FAILURE(say_yes());
    const auto yes = interpretations_.wait([&](const msg::Interpretation& i) { return i.rule() == "accept"; }, 10s);
    ASSERT_TRUE(yes) << "'yes' was not understood";
    EXPECT_TRUE(yes->understood()) << yes->reason();
    EXPECT_EQ(yes->summary(), "accepted suggestion " + s.suggestion_id() + " (program tour)");
    const auto q = sent_.wait([](const msg::TaskRequest& r) { return r.source() == "suggestion"; }, 10s);
    ASSERT_TRUE(q) << "no TaskRequest for the accepted suggestion";
    EXPECT_EQ(q->action(), msg::TASK_EXECUTE);
    EXPECT_EQ(q->robot_id(), "cye");
    EXPECT_EQ(q->priority(), 3);
    EXPECT_EQ(q->primitives(), s.remaining());
    const auto line = interpretations_.wait([&](const msg::Interpretation& i) { return i.request_id() == q->request_id(); }, 5s);
    ASSERT_TRUE(line);
    EXPECT_EQ(line->summary().rfind("running the rest of program tour", 0), 0u) << line->summary();
    EXPECT_NE(line->summary().find("accepted by voice"), std::string::npos) << line->summary();
    ASSERT_TRUE(completes(q->request_id(), 90s)) << "the accepted rest did not run";
    // A state published after the completion (the robot's state topic runs behind its status).
    EXPECT_TRUE(reaches(states_, "cye", [](const msg::RobotState& x) {
        return std::abs(x.pose().x() - kPoints[2].first) <= 0.25 && std::abs(x.pose().y() - kPoints[2].second) <= 0.25;
    }, 5s)) << "the robot is not at the program's last point; last state at " << states_.last().value_or(msg::RobotState{}).pose().x()
            << ", " << states_.last().value_or(msg::RobotState{}).pose().y();
    // Accepted: not suggested again while it runs (nor after, at the program's end state).
    EXPECT_FALSE(suggestions_.log.wait([](const msg::Suggestion& g) { return g.program_name() == "tour"; }, 2s));
    // One request for the answer (the voice's reaches the seam directly; its copy read back
    // over the bus is passed over).
    EXPECT_FALSE(sent_.wait([](const msg::TaskRequest& r) { return r.source() == "suggestion"; }, 100ms));
}

TEST_F(IntentionProcess, ModelsSurviveARestartAndDeclineSuppresses)
{
    ASSERT_NO_FATAL_FAILURE(start_all());
    ASSERT_NO_FATAL_FAILURE(teach());
    // A new pbi-interpret: the model comes from the file, with no new execution.
    interpret_->signal(SIGTERM);
    ASSERT_EQ(interpret_->wait(10s), std::optional<int>(0));
    trellis_.log.skip_all();
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    const auto t = trellis_.log.wait([](const msg::IntentionTrellis& x) { return x.state_labels().size() == 6; }, 10s);
    ASSERT_TRUE(t) << "the restarted pbi-interpret has no model of tour";
    const auto s = drive_first_part();
    ASSERT_FALSE(s.suggestion_id().empty());
    ASSERT_NO_FATAL_FAILURE(check_suggestion(s));
    // DECLINE: a line for the feed, and no suggestion of tour while the user goes on with it.
    answer(s, msg::SUGGESTION_DECLINE);
    const auto line = interpretations_.wait(
        [](const msg::Interpretation& i) { return i.summary().rfind("declined suggestion", 0) == 0; }, 5s);
    ASSERT_TRUE(line);
    EXPECT_NE(line->summary().find("program tour"), std::string::npos) << line->summary();
    ASSERT_TRUE(completes(second_));
    suggestions_.log.skip_all();
    const auto third = send(msg::TASK_EXECUTE, "Goto", {go(kPoints[2])});
    ASSERT_TRUE(completes(third.request_id()));
    EXPECT_FALSE(suggestions_.log.wait([](const msg::Suggestion& g) { return g.program_name() == "tour"; }, 2s))
        << "suggested again after the decline";
    EXPECT_FALSE(sent_.wait([](const msg::TaskRequest& r) { return r.source() == "suggestion"; }, 100ms));
}

// A run the user stops teaches nothing (no model, no file); a complete one then does.
TEST_F(IntentionProcess, AStoppedRunTeachesNothing)
{
    ASSERT_NO_FATAL_FAILURE(start_all());
    ASSERT_TRUE(commands_.write(program_save("save-tour", "tour", {go(kPoints[0]), go(kPoints[1]), go(kPoints[2])})));
    ASSERT_TRUE(interpretations_.wait([](const msg::Interpretation& i) { return i.command_id() == "save-tour"; }, 30s));
    const std::string run = execute_program("tour");
    ASSERT_TRUE(statuses_.wait(
        [&](const msg::ArbitrationStatus& s) {
            return !s.running().empty() && s.running()[0].request_id() == run && s.running()[0].next_primitive() == 1;
        },
        30s));
    const auto stop = send(msg::TASK_EXECUTE, "Stop", {msg::primitive_call("Stop", {})}, "", 10);
    ASSERT_TRUE(completes(stop.request_id()));
    std::this_thread::sleep_for(2s);  // longer than the seam waits for late primitive statuses
    EXPECT_FALSE(fs::exists(rig_.dir() / "programs.models.pb"));
    const auto again = send(msg::TASK_EXECUTE_PROGRAM, "ExecuteProgram", {}, "tour", 3);
    ASSERT_TRUE(completes(again.request_id()));
    for (int i = 0; i < 50 && !fs::exists(rig_.dir() / "programs.models.pb"); ++i) {
        std::this_thread::sleep_for(100ms);
    }
    EXPECT_TRUE(fs::exists(rig_.dir() / "programs.models.pb"));
}

// A damaged models file is not used and not lost: moved aside, the service serves on.
TEST_F(IntentionProcess, ADamagedModelsFileIsMovedAsideAndTheServiceStarts)
{
    rig_.write("programs.models.pb", "not a model file \xff\xfe");
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    EXPECT_FALSE(fs::exists(rig_.dir() / "programs.models.pb"));
    ASSERT_TRUE(fs::exists(rig_.dir() / "programs.models.pb.damaged"));
    EXPECT_EQ(fs::file_size(rig_.dir() / "programs.models.pb.damaged"), 19u);
    // Still serving: a program command is answered.
    ASSERT_TRUE(commands_.write(program_save("save-after", "after", {go(kPoints[0])})));
    const auto i = interpretations_.wait([](const msg::Interpretation& x) { return x.command_id() == "save-after"; }, 10s);
    ASSERT_TRUE(i);
    EXPECT_TRUE(i->understood()) << i->reason();
}

TEST_F(IntentionProcess, ABadIntentionKeyExitsTwoNamingIt)
{
    const std::string bad = rig_.write("bad.yaml", "semantics: " + ServiceRig::deploy("semantics.xml") +
                                                       "\nlibrary: programs.pb\nintention:\n  enable: true\n  min_confidence: 1.5\n");
    Process p(logged_command("pbi-interpret", {"--config", bad}), rig_.env());
    const auto line = p.read_line(20s);
    ASSERT_TRUE(line);
    EXPECT_NE(line->find("bad.yaml:5"), std::string::npos) << *line;
    EXPECT_NE(line->find("min_confidence"), std::string::npos) << *line;
    EXPECT_EQ(p.wait(10s), std::optional<int>(2));
}

}  // namespace
}  // namespace pbi::testing
