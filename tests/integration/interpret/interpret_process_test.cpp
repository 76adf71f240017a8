// pbi-interpret in its own process, driven by hand-made SpeechEvents and
// GestureEvents over DDS: every row of Table 5 gives its TaskRequest (task, priority,
// bound parameters, robot), refusals are published with their reason, ProgramCommands
// change the library file and topic, a malformed database exits 2 with one line. Then
// thesis scenario 1's programming session with the real pbi-arbiter and pbi-robot:
// "program one"; point + "go there" twice; "complete"; "execute program one"; a waive
// during its execution kept as revision 2 by "complete program one".
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "matched.hpp"
#include "messages.hpp"
#include "reader_log.hpp"
#include "service_command.hpp"
#include "service_rig.hpp"
#include "store/library.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// gesture_latency is generous (2 s) so that a loaded machine, delivering pbi/speech before
// pbi/gesture, still binds: the order of two topics' samples is not guaranteed.
class InterpretProcess : public ::testing::Test {
protected:
    void start_interpret()
    {
        interpret_ = &rig_.start("pbi-interpret", {"--config", config_});
        ASSERT_TRUE(all_matched(1, 60s, speech_, gesture_, commands_, suggestions_, requests_.reader, interpretations_.reader,
                                library_.reader));
    }

    std::string new_id(std::string prefix)
    {
        prefix += std::to_string(++seq_);
        return prefix;
    }
    // An utterance of `words` (0.3 s per word) that started `ago` seconds before now.
    msg::SpeechEvent say(const std::string& parse, const std::string& words, double ago = 0.6)
    {
        msg::SpeechEvent e = speech_event(parse, words, now_ns() - static_cast<int64_t>(ago * 1e9));
        e.event_id(new_id("speech-"));
        e.source_id("test");
        EXPECT_TRUE(speech_.write(e));
        return e;
    }
    msg::GestureEvent gesture(const std::string& symbol, const std::string& cls, std::vector<msg::Parameter> params,
                              double ago = 0.8, double length = 0.6)
    {
        msg::GestureEvent g;
        g.event_id(new_id("gesture-"));
        g.user_id("tester");
        g.symbol(symbol);
        g.start_time(now_ns() - static_cast<int64_t>(ago * 1e9));
        g.end_time(g.start_time() + static_cast<int64_t>(length * 1e9));
        params.push_back(msg::word_parameter("class", cls));
        g.parameters(params);
        EXPECT_TRUE(gesture_.write(g));
        return g;
    }
    msg::GestureEvent point(double x, double y, double ago = 0.8)
    {
        return gesture("PTI", "Point", {msg::point_parameter("target", x, y)}, ago);
    }
    msg::GestureEvent two_hands(double x0, double y0, double x1, double y1)
    {
        msg::Parameter c;
        c.name("corners");
        c.kind(msg::PARAMETER_POINTS);
        msg::Point3 a, b;
        a.x(x0);
        a.y(y0);
        b.x(x1);
        b.y(y1);
        c.points({a, b});
        return gesture("PT2", "Point", {c});
    }
    // The next TaskRequest, and the Interpretation that names it.
    msg::TaskRequest request()
    {
        auto q = requests_.log.next();
        EXPECT_TRUE(q) << "no TaskRequest";
        if (!q) {
            return {};
        }
        const std::string id = q->request_id();
        auto i = interpretations_.log.wait([&](const msg::Interpretation& x) { return x.request_id() == id; });
        EXPECT_TRUE(i && i->understood()) << id;
        return *q;
    }
    msg::Interpretation refusal()
    {
        auto i = interpretations_.log.wait([](const msg::Interpretation& x) { return !x.understood(); });
        EXPECT_TRUE(i) << "no refusal";
        return i ? *i : msg::Interpretation();
    }

    ServiceRig rig_{"interpret-process"};
    const std::string config_ =
        rig_.write("interpret.yaml", "semantics: " + ServiceRig::deploy("semantics.xml") +
                                         "\nlibrary: programs.pb\nlog_level: warn\nbinding_window: 1.5\ngesture_latency: 2.0\n"
                                         "robots: [cye, yellow]\nnames:\n  cye: [cye]\n  yellow: [yellow]\n");
    bus::Publisher<msg::SpeechEvent>& speech_ = rig_.publisher(bus::topics::kSpeech);
    bus::Publisher<msg::GestureEvent>& gesture_ = rig_.publisher(bus::topics::kGesture);
    bus::Publisher<msg::ProgramCommand>& commands_ = rig_.publisher(bus::topics::kProgramCommand);
    bus::Publisher<msg::Suggestion>& suggestions_ = rig_.publisher(bus::topics::kSuggestion);
    // The logs whose readers start_interpret() proves matched (ReaderLog); the library's
    // with its disposals.
    ReaderLog<msg::TaskRequest> requests_{rig_.bus(), bus::topics::kTaskRequest};
    ReaderLog<msg::Interpretation> interpretations_{rig_.bus(), bus::topics::kInterpretation};
    ReaderLog<msg::Program> library_{rig_.bus(), bus::topics::kProgramLibrary};
    SampleLog<msg::SuggestionResponse>& responses_ = rig_.log(bus::topics::kSuggestionResponse);
    Process* interpret_ = nullptr;
    int seq_ = 0;
};

double scalar(const msg::PrimitiveCall& c, const std::string& name)
{
    for (const auto& p : c.parameters()) {
        if (p.name() == name && !p.values().empty()) {
            return p.values()[0];
        }
    }
    ADD_FAILURE() << c.primitive() << " has no " << name;
    return 0;
}
msg::Point3 point_of(const msg::PrimitiveCall& c, const std::string& name)
{
    for (const auto& p : c.parameters()) {
        if (p.name() == name && !p.points().empty()) {
            return p.points()[0];
        }
    }
    ADD_FAILURE() << c.primitive() << " has no " << name;
    return {};
}

TEST_F(InterpretProcess, EveryTable5RowBecomesItsTaskRequest)
{
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    // Row 1: "Stop" / two closed fists -> Stop, high
    say("stop", "stop");
    auto q = request();
    EXPECT_EQ(q.task(), "Stop");
    EXPECT_EQ(q.priority(), 10);
    EXPECT_EQ(q.robot_id(), "cye");
    EXPECT_EQ(q.source(), "voice");
    gesture("GP2", "Grasp", {});
    q = request();
    EXPECT_EQ(q.task(), "Stop");
    EXPECT_EQ(q.priority(), 10);
    EXPECT_EQ(q.source(), "gesture");
    // Row 2: "go there" + Point -> Goto(P), medium; the point before the words
    point(1.2, 0.4, 0.9);
    say("goto_deictic", "go there", 0.5);
    q = request();
    EXPECT_EQ(q.task(), "Goto");
    EXPECT_EQ(q.priority(), 5);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "position").x(), 1.2);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "position").y(), 0.4);
    // ... and the point after the words: pbi-interpret has them before it is sent, and it
    // begins 0.2 s after they end, however long that took
    const msg::SpeechEvent words = say("goto_deictic", "go to that", 1.0);
    ASSERT_TRUE(speech_.wait_for_acknowledgments(20s));
    point(-0.5, 1.5, static_cast<double>(now_ns() - (words.words().back().end_time() + 200'000'000)) * 1e-9);
    q = request();
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "position").x(), -0.5);
    // Row 3: "go"/"move" + direction -> Move(v)
    say("move_direction", "move forward");
    q = request();
    EXPECT_EQ(q.task(), "Move");
    EXPECT_EQ(q.priority(), 5);
    EXPECT_DOUBLE_EQ(scalar(q.primitives().at(0), "velocity"), 0.3);
    say("move_direction", "go left");
    q = request();
    ASSERT_EQ(q.primitives().size(), 2u);
    EXPECT_EQ(q.primitives()[0].primitive(), "Turn");
    EXPECT_EQ(q.primitives()[1].primitive(), "Move");
    // Row 4: Waive, or "go" + Waive -> Move(v) at the waive's speed
    gesture("WVF", "Waive", {msg::scalar_parameter("speed", 0.25)}, 2.6);  // well before the "go" below
    q = request();
    EXPECT_EQ(q.task(), "Move");
    EXPECT_DOUBLE_EQ(scalar(q.primitives().at(0), "velocity"), 0.25);
    say("move", "go", 0.2);
    gesture("WVB", "Waive", {msg::scalar_parameter("speed", 0.2)}, 0.4);
    q = request();
    EXPECT_DOUBLE_EQ(scalar(q.primitives().at(0), "velocity"), -0.2);
    EXPECT_EQ(q.source(), "voice+gesture");
    // Row 5: "go home"
    say("go_home", "go home");
    q = request();
    EXPECT_EQ(q.task(), "GoHome");
    EXPECT_EQ(q.priority(), 5);
    // Row 6: "vacuum on" / "off"
    say("vacuum", "vacuum on");
    q = request();
    EXPECT_EQ(q.task(), "Vacuum");
    EXPECT_EQ(q.primitives().at(0).parameters().at(0).word(), "on");
    say("vacuum", "vacuum off");
    EXPECT_EQ(request().primitives().at(0).parameters().at(0).word(), "off");
    // Row 7: "turn" / "turn right"
    say("turn", "turn");
    q = request();
    EXPECT_EQ(q.task(), "Turn");
    EXPECT_GT(scalar(q.primitives().at(0), "angular_velocity"), 0);
    say("turn", "turn right");
    EXPECT_LT(scalar(request().primitives().at(0), "angular_velocity"), 0);
    // Row 8: "cover this area" + two hands pointing -> AreaCoverage(P1, P2)
    two_hands(0.5, -1.0, 2.5, 1.0);
    say("cover_area", "cover this area", 0.5);
    q = request();
    EXPECT_EQ(q.task(), "AreaCoverage");
    EXPECT_EQ(q.priority(), 5);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "p0").x(), 0.5);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "p1").y(), 1.0);
    // Rows 9-11: "program one", "complete", "execute program one" -> low
    say("program", "program one");
    q = request();
    EXPECT_EQ(q.action(), msg::TASK_START_PROGRAMMING);
    EXPECT_EQ(q.program_name(), "one");
    EXPECT_EQ(q.priority(), 3);
    say("complete", "complete");
    q = request();
    EXPECT_EQ(q.action(), msg::TASK_FINISH_PROGRAMMING);
    EXPECT_EQ(q.program_name(), "one");
    EXPECT_EQ(q.priority(), 3);
    // (no program "one" is in the library yet: interpretation refuses to execute it)
    say("execute_program", "execute program one");
    EXPECT_EQ(refusal().reason(), "'execute program one': no program 'one' in the library");
    // Addressing: a name addresses a robot, which stays addressed
    say("stop", "yellow robot stop");
    EXPECT_EQ(request().robot_id(), "yellow");
    say("go_home", "go home");
    EXPECT_EQ(request().robot_id(), "yellow");
    EXPECT_EQ(requests_.log.size(), 18u);
}

TEST_F(InterpretProcess, GoThereWithoutAPointingGestureIsRefusedWithTheReason)
{
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    const auto e = say("goto_deictic", "go there");
    const auto i = refusal();
    EXPECT_EQ(i.reason(), "'go there' without a pointing gesture");
    EXPECT_EQ(i.rule(), "goto_deictic");
    ASSERT_EQ(i.speech_event_ids().size(), 1u);
    EXPECT_EQ(i.speech_event_ids()[0], e.event_id());
    EXPECT_EQ(requests_.log.size(), 0u);
    say("stop", "green stop");
    EXPECT_EQ(refusal().reason(), "'green stop': no robot called 'green'");
}

TEST_F(InterpretProcess, ProgramCommandsChangeTheFileAndTheLibraryTopic)
{
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    msg::ProgramCommand c =
        program_save("save-1", "one", {msg::primitive_call("Goto", {msg::point_parameter("position", 1, 1)})}, "mobile-vacuum");
    ASSERT_TRUE(commands_.write(c));
    c.command_id("save-2");
    ASSERT_TRUE(commands_.write(c));
    auto answer = interpretations_.log.wait([](const msg::Interpretation& i) { return i.command_id() == "save-2"; });
    ASSERT_TRUE(answer);
    EXPECT_TRUE(answer->understood());
    EXPECT_EQ(answer->summary(), "saved program one rev 2");
    auto stored = library_.log.wait([](const msg::Program& x) { return x.revision() == 2; });
    ASSERT_TRUE(stored);
    EXPECT_EQ(stored->name(), "one");
    EXPECT_EQ(store::ProgramLibrary::read(rig_.dir() / "programs.pb").at("one").revision(), 2u);
    // A deletion of a program that does not exist names it and changes nothing.
    c.command_id("del-x");
    c.action(msg::PROGRAM_DELETE);
    msg::Program x;
    x.name("nine");
    c.target(x);
    ASSERT_TRUE(commands_.write(c));
    answer = interpretations_.log.wait([](const msg::Interpretation& i) { return i.command_id() == "del-x"; });
    ASSERT_TRUE(answer);
    EXPECT_FALSE(answer->understood());
    EXPECT_EQ(answer->reason(), "no program 'nine'");
    // A restarted pbi-interpret republishes the stored library for late joiners.
    interpret_->signal(SIGTERM);
    EXPECT_EQ(interpret_->wait(10s), std::optional<int>(0));
    ReaderLog<msg::Program> late{rig_.bus(), bus::topics::kProgramLibrary};
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    auto again = late.log.wait([](const msg::Program& s) { return s.name() == "one"; });
    ASSERT_TRUE(again);
    EXPECT_EQ(again->revision(), 2u);
    // Delete disposes the instance.
    c.command_id("del-1");
    x.name("one");
    c.target(x);
    ASSERT_TRUE(commands_.write(c));
    answer = interpretations_.log.wait([](const msg::Interpretation& i) { return i.command_id() == "del-1"; });
    ASSERT_TRUE(answer);
    EXPECT_EQ(answer->summary(), "deleted program one");
    EXPECT_TRUE(library_.disposals.next(10s));
    EXPECT_TRUE(store::ProgramLibrary::read(rig_.dir() / "programs.pb").empty());
}

// `pbi program list|show|delete|rename` against the running pbi-interpret.
TEST_F(InterpretProcess, PbiProgramVerbs)
{
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    for (const std::string name : {"one", "two"}) {
        ASSERT_TRUE(commands_.write(program_save("save-" + name, name,
                                                 {msg::primitive_call("Goto", {msg::point_parameter("position", 1.5, -0.25)}),
                                                  msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")})},
                                                 "mobile-vacuum")));
        ASSERT_TRUE(interpretations_.log.wait([&](const msg::Interpretation& i) { return i.command_id() == "save-" + name; }));
    }
    auto run = [&](const std::string& args) {
        Process p({"/bin/sh", "-c", bin_dir() + "/pbi program " + args + " 2>&1"}, rig_.env());
        std::vector<std::string> lines;
        while (auto l = p.read_line(20s)) {
            lines.push_back(*l);
        }
        const auto code = p.wait(20s);
        lines.push_back("exit " + (code ? std::to_string(*code) : std::string("?")));
        return lines;
    };
    using V = std::vector<std::string>;
    EXPECT_EQ(run("list"), (V{"one rev 1 primitives 2 kind mobile-vacuum author test",
                              "two rev 1 primitives 2 kind mobile-vacuum author test", "exit 0"}));
    EXPECT_EQ(run("show one"), (V{"one rev 1 kind mobile-vacuum author test", "  1. Goto (1.50, -0.25)", "  2. Vacuum on", "exit 0"}));
    EXPECT_EQ(run("show nine"), (V{"pbi program show: no program 'nine' (the library has: one, two)", "exit 1"}));
    EXPECT_EQ(run("rename one kitchen"), (V{"renamed program one to kitchen rev 2", "exit 0"}));
    EXPECT_EQ(run("rename two kitchen"), (V{"pbi program rename two: rename 'two': a program 'kitchen' exists", "exit 1"}));
    EXPECT_EQ(run("delete nine"), (V{"pbi program delete nine: no program 'nine'", "exit 1"}));
    EXPECT_EQ(run("delete two"), (V{"deleted program two", "exit 0"}));
    EXPECT_EQ(run("list --file " + (rig_.dir() / "programs.pb").string()),
              (V{"kitchen rev 2 primitives 2 kind mobile-vacuum author test", "exit 0"}));
    EXPECT_EQ(run("list"), (V{"kitchen rev 2 primitives 2 kind mobile-vacuum author test", "exit 0"}));
}

TEST_F(InterpretProcess, YesAnswersTheSuggestion)
{
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    msg::Suggestion s;
    s.robot_id("cye");
    s.suggestion_id("sug-7");
    s.program_name("one");
    ASSERT_TRUE(suggestions_.write(s));
    ASSERT_TRUE(suggestions_.wait_for_acknowledgments(20s));  // pbi-interpret has it before the "yes"
    say("accept", "yes");
    auto r = responses_.next();
    ASSERT_TRUE(r);
    EXPECT_EQ(r->suggestion_id(), "sug-7");
    EXPECT_EQ(r->answer(), msg::SUGGESTION_ACCEPT);
    EXPECT_EQ(r->responder(), "voice");
}

TEST_F(InterpretProcess, AMalformedDatabaseExitsTwoWithOneLine)
{
    const std::string xml = rig_.write("bad.xml", "<semantics>\n<rule name=\"go\" task=\"Goto\" priority=\"medium\">\n"
                                                  "<speech parse=\"goto_deictic\"/>\n<call primitive=\"Goto\">\n"
                                                  "<point name=\"position\" from=\"gesture\" param=\"target\"/>\n</call>\n"
                                                  "</rule>\n</semantics>\n");
    Process p(logged_command("pbi-interpret", {"--config", rig_.write("bad.yaml", "semantics: bad.xml\nlibrary: programs.pb\n")}),
              rig_.env());
    const auto line = p.read_line(20s);
    ASSERT_TRUE(line);
    EXPECT_EQ(*line, "pbi-interpret: " + xml +
                         ":5: rule 'go': parameter 'position' binds from the gesture, but the rule has no <gesture> (put it first)");
    EXPECT_FALSE(p.read_line(2s));
    EXPECT_EQ(p.wait(10s), std::optional<int>(2));
}

TEST_F(InterpretProcess, ADamagedLibraryOrABadConfigExitsTwoNamingIt)
{
    const std::string library = rig_.write("programs.pb", "not a library \xff\xfe");
    Process p(logged_command("pbi-interpret", {"--config", config_}), rig_.env());
    auto line = p.read_line(20s);
    ASSERT_TRUE(line);
    EXPECT_EQ(line->rfind("pbi-interpret: " + library + ": not a program library", 0), 0u) << *line;
    EXPECT_EQ(p.wait(10s), std::optional<int>(2));
    EXPECT_EQ(fs::file_size(library), 16u);  // left as it was
    const std::string typo = rig_.write("typo.yaml", "semantics: " + ServiceRig::deploy("semantics.xml") + "\nbinding_windw: 2\n");
    Process q(logged_command("pbi-interpret", {"--config", typo}), rig_.env());
    line = q.read_line(20s);
    ASSERT_TRUE(line);
    EXPECT_NE(line->find("typo.yaml:2"), std::string::npos) << *line;
    EXPECT_NE(line->find("binding_windw"), std::string::npos) << *line;
    EXPECT_EQ(q.wait(10s), std::optional<int>(2));
}

TEST_F(InterpretProcess, MalformedSamplesAreRefusedAndTheServiceGoesOn)
{
    ASSERT_NO_FATAL_FAILURE(start_interpret());
    // The refusals, in whatever order they come (each waits for its own gesture window).
    auto refused = [&](std::set<std::string> reasons) {
        while (!reasons.empty()) {
            const auto i = interpretations_.log.wait(
                [&](const msg::Interpretation& x) { return !x.understood() && reasons.count(x.reason()) > 0; });
            if (!i) break;
            reasons.erase(i->reason());
        }
        return reasons;
    };
    msg::SpeechEvent empty;  // no words, no times
    empty.event_id("empty");
    empty.accepted(true);
    empty.parse("goto_deictic");
    ASSERT_TRUE(speech_.write(empty));
    // A non-finite gesture is refused where it enters (counted, logged with its field), so
    // the "go there" after it finds no pointing gesture.
    gesture("PTI", "Point", {msg::point_parameter("target", std::nan(""), 1.0)}, 0.9);
    say("goto_deictic", "go there", 0.4);
    msg::Parameter corners;  // a two-hand point without its corners
    corners.name("corners");
    corners.kind(msg::PARAMETER_POINTS);
    gesture("PT2", "Point", {corners}, 0.8);
    say("cover_area", "cover area", 0.3);
    EXPECT_EQ(refused({"'' without a pointing gesture", "'go there' without a pointing gesture",
                       "'cover area': the gesture has no 'corners'"}),
              std::set<std::string>{});
    say("stop", "stop");  // still serving
    EXPECT_EQ(request().task(), "Stop");
}

// ---- Scenario 1's programming session, with pbi-arbiter and pbi-robot.

class ProgrammingSession : public InterpretProcess {
protected:
    void start_all()
    {
        rig_.write("test.world", "room -0.6 -2.5 6.4 2.5\n");
        rig_.start("pbi-robot", {"--config", rig_.write("robot.yaml", "world: test.world\ntime_scale: 4\nlog_level: warn\n"
                                                                      "map:\n  extent: [-1, -3, 7, 3]\n")});
        rig_.start("pbi-arbiter", {"--config", rig_.write("arbiter.yaml", "policy: " + ServiceRig::deploy("arbitration-policy.yaml") +
                                                                              "\nheartbeat_period: 0.1\nlog_level: warn\n")});
        ASSERT_NO_FATAL_FAILURE(start_interpret());
        ASSERT_TRUE(status([](const msg::ArbitrationStatus&) { return true; }, 30s))
            << "no ArbitrationStatus: the arbiter does not know the robot";
        // pbi-interpret's requests reach the arbiter.
        ASSERT_TRUE(rig_.bus().wait_for_endpoints(
            [](const std::vector<bus::EndpointInfo>& eps) {
                int n = 0;
                for (const auto& e : eps) {
                    n += e.topic == bus::topics::kTaskRequest.name && e.participant.rfind("pbi-arbiter", 0) == 0 &&
                         e.kind == bus::EndpointInfo::Kind::kSubscriber;
                    n += e.topic == bus::topics::kProgramCommand.name && e.participant.rfind("pbi-arbiter", 0) == 0 &&
                         e.kind == bus::EndpointInfo::Kind::kPublisher;
                }
                return n >= 2;
            },
            20s));
        // Seeing both endpoints is not enough: DDS matches each side on its own, and a
        // request written before the arbiter's reader has matched pbi-interpret's writer is
        // lost (a "program one" was, once: no learning status). "stop", harmless on an
        // idle robot, is said until the arbiter decides one.
        bool through = false;
        for (int i = 0; i < 30 && !through; ++i) {
            say("stop", "stop");
            if (const auto q = requests_.log.next(2s)) {
                const std::string id = q->request_id();
                through = status([&](const msg::ArbitrationStatus& s) { return s.last_request_id() == id; }, 2s).has_value();
            }
        }
        ASSERT_TRUE(through) << "pbi-interpret's requests never reached pbi-arbiter";
        std::this_thread::sleep_for(1s);  // late answers to the stops said before
        requests_.log.skip_all();
        interpretations_.log.skip_all();
        statuses_.skip_all();
    }
    // The first status of cye, from the read position on, that satisfies `pred`.
    std::optional<msg::ArbitrationStatus> status(const std::function<bool(const msg::ArbitrationStatus&)>& pred,
                                                 std::chrono::milliseconds timeout = 20s)
    {
        return statuses_.wait([&](const msg::ArbitrationStatus& s) { return s.robot_id() == "cye" && pred(s); }, timeout);
    }
    std::optional<msg::ArbitrationStatus> decision(const std::string& id, msg::ArbitrationOutcome o,
                                                   std::chrono::milliseconds timeout = 60s)
    {
        return status([&](const msg::ArbitrationStatus& s) { return s.last_request_id() == id && s.last_outcome() == o; }, timeout);
    }
    SampleLog<msg::ArbitrationStatus>& statuses_ = rig_.log(bus::topics::kTaskStatus);
};

TEST_F(ProgrammingSession, Scenario1ProgramOneGoThereTwiceCompleteExecute)
{
    ASSERT_NO_FATAL_FAILURE(start_all());
    say("program", "program one");
    auto q = request();
    ASSERT_EQ(q.action(), msg::TASK_START_PROGRAMMING);
    ASSERT_TRUE(status([](const msg::ArbitrationStatus& s) { return s.learning() && s.learning_program() == "one"; }));
    const std::vector<std::pair<double, double>> targets = {{1.0, 0.5}, {1.6, -0.4}};
    for (const auto& [x, y] : targets) {
        point(x, y, 0.9);
        say("goto_deictic", "go there", 0.5);
        q = request();
        ASSERT_EQ(q.task(), "Goto");
        ASSERT_TRUE(decision(q.request_id(), msg::ARBITRATION_COMPLETE)) << "Goto (" << x << ", " << y << ") did not complete";
    }
    say("complete", "complete");
    q = request();
    ASSERT_EQ(q.action(), msg::TASK_FINISH_PROGRAMMING);
    // The arbiter sends what it recorded; pbi-interpret stores it and publishes it.
    const auto saved = interpretations_.log.wait([](const msg::Interpretation& i) { return !i.command_id().empty(); }, 30s);
    ASSERT_TRUE(saved);
    EXPECT_TRUE(saved->understood()) << saved->reason();
    EXPECT_EQ(saved->summary(), "saved program one rev 1");
    const auto published = library_.log.wait([](const msg::Program& p) { return p.name() == "one"; });
    ASSERT_TRUE(published);
    const auto lib = store::ProgramLibrary::read(rig_.dir() / "programs.pb");
    ASSERT_EQ(lib.count("one"), 1u);
    const msg::Program& one = lib.at("one");
    EXPECT_EQ(one.revision(), 1u);
    EXPECT_EQ(one.author(), "voice");  // the arbiter names who finished it
    ASSERT_EQ(one.primitives().size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(one.primitives()[k].primitive(), "Goto");
        EXPECT_DOUBLE_EQ(point_of(one.primitives()[k], "position").x(), targets[k].first);
        EXPECT_DOUBLE_EQ(point_of(one.primitives()[k], "position").y(), targets[k].second);
    }
    EXPECT_EQ(*published, one);
    // "execute program one": a low-priority task that the arbiter starts.
    say("execute_program", "execute program one");
    q = request();
    EXPECT_EQ(q.action(), msg::TASK_EXECUTE_PROGRAM);
    EXPECT_EQ(q.program_name(), "one");
    EXPECT_EQ(q.priority(), 3);
    const auto started = decision(q.request_id(), msg::ARBITRATION_START);
    ASSERT_TRUE(started);
    ASSERT_EQ(started->running().size(), 1u);
    EXPECT_EQ(started->running()[0].program_name(), "one");
    EXPECT_EQ(started->running()[0].primitive_count(), 2u);
    // On the second Goto the user waives the robot back (an adjustment: the Move preempts
    // the program, which resumes and ends); "complete program one" keeps it, revision 2.
    ASSERT_TRUE(status([](const msg::ArbitrationStatus& s) {
        return !s.running().empty() && s.running()[0].program_name() == "one" && s.running()[0].next_primitive() == 1;
    }));
    gesture("WVB", "Waive", {msg::scalar_parameter("speed", 0.2)}, 0.7);
    const auto waive = request();
    ASSERT_EQ(waive.task(), "Move");
    ASSERT_TRUE(decision(waive.request_id(), msg::ARBITRATION_PREEMPTION));
    ASSERT_TRUE(decision(q.request_id(), msg::ARBITRATION_COMPLETE)) << "the program did not end";
    say("complete", "complete program one");
    const auto kept = interpretations_.log.wait([](const msg::Interpretation& i) { return i.summary().rfind("keeping", 0) == 0; });
    ASSERT_TRUE(kept);
    EXPECT_EQ(kept->summary(), "keeping 1 adjustments of program one: 3 primitives");
    const auto rev2 = interpretations_.log.wait([](const msg::Interpretation& i) { return !i.command_id().empty(); });
    ASSERT_TRUE(rev2);
    EXPECT_EQ(rev2->summary(), "saved program one rev 2");
    const msg::Program two = store::ProgramLibrary::read(rig_.dir() / "programs.pb").at("one");
    EXPECT_EQ(two.revision(), 2u);
    ASSERT_EQ(two.primitives().size(), 3u);
    EXPECT_EQ(two.primitives()[0], one.primitives()[0]);
    EXPECT_EQ(two.primitives()[1], waive.primitives()[0]);
    EXPECT_EQ(two.primitives()[2], one.primitives()[1]);
}

// Every primitive call the shipped database makes fits what the real robot advertises:
// the arbiter (checking against pbi-robot's RobotCapabilities) rejects none of them.
TEST_F(ProgrammingSession, EveryRowsCallIsAcceptedByTheRealRobot)
{
    ASSERT_NO_FATAL_FAILURE(start_all());
    auto accepted = [&](const std::string& what) {
        const msg::TaskRequest q = request();
        const auto s = status([&](const msg::ArbitrationStatus& x) { return x.last_request_id() == q.request_id(); });
        ASSERT_TRUE(s) << what << ": no decision";
        EXPECT_NE(s->last_outcome(), msg::ARBITRATION_REJECT) << what << ": " << s->last_reason();
    };
    say("stop", "stop");
    accepted("stop");
    gesture("GP2", "Grasp", {});
    accepted("two fists");
    point(1.0, 0.5, 0.9);
    say("goto_deictic", "go there", 0.5);
    accepted("go there");
    point(1.5, 0.0, 0.9);
    say("move_deictic", "go this way", 0.5);
    accepted("go this way");
    for (const std::string d : {"forward", "back", "backward", "right", "left"}) {
        say("move_direction", "go " + d);
        accepted("go " + d);
    }
    gesture("WVF", "Waive", {msg::scalar_parameter("speed", 0.3)});
    accepted("waive forward");
    gesture("WVB", "Waive", {msg::scalar_parameter("speed", 0.3)}, 2.8);
    accepted("waive backward");
    gesture("TNI", "Turn", {msg::scalar_parameter("rate", 0.9)}, 2.8);
    accepted("turn gesture");
    say("go_home", "go home");
    accepted("go home");
    say("vacuum", "vacuum on");
    accepted("vacuum on");
    say("vacuum", "vacuum off");
    accepted("vacuum off");
    say("turn", "turn");
    accepted("turn");
    say("turn", "turn right");
    accepted("turn right");
    two_hands(0.5, -1.0, 2.0, 1.0);
    say("cover_area", "cover this area", 0.5);
    accepted("cover this area");
    say("stop", "stop");
    accepted("stop at the end");
}

}  // namespace
}  // namespace pbi::testing
