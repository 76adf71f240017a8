// Interpretation with the shipped semantics database: every row of Table 5 from hand-made
// speech and gesture events, deictic binding in time (before, after, nearest, too far),
// gesture-only and speech-only commands, addressing, the programming mode, refusals.
#include <sstream>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "interpretation/interpreter.hpp"

namespace pbi::interpretation {
namespace {

constexpr int64_t kT0 = 1'800'000'000'000'000'000;  // an epoch time, ns
int64_t at(double s) { return kT0 + static_cast<int64_t>(s * 1e9); }

struct Recorder : Outputs {
    std::vector<msg::TaskRequest> requests;
    std::vector<msg::Interpretation> interpretations;
    std::vector<msg::SuggestionResponse> responses;
    void request(const msg::TaskRequest& r) override { requests.push_back(r); }
    void interpretation(const msg::Interpretation& i) override { interpretations.push_back(i); }
    void suggestion_response(const msg::SuggestionResponse& r) override { responses.push_back(r); }
    std::vector<msg::Program> saved;
    void save_program(const msg::Program& p) override { saved.push_back(p); }
};

int counter = 0;

// prefix + a new number (spelled out: GCC 12 -Wrestrict false positive on "g" + std::to_string).
std::string new_id(std::string prefix)
{
    prefix += std::to_string(++counter);
    return prefix;
}

// An utterance starting at `start` s, 0.3 s per word.
msg::SpeechEvent speech(const std::string& parse, const std::string& words, double start)
{
    msg::SpeechEvent e;
    e.event_id(new_id("s"));
    e.parse(parse);
    e.accepted(true);
    std::istringstream in(words);
    std::string w;
    std::vector<msg::RecognizedWord> ws;
    double t = start;
    while (in >> w) {
        msg::RecognizedWord rw;
        rw.text(w);
        rw.start_time(at(t));
        rw.end_time(at(t + 0.3));
        rw.confidence(0.9);
        ws.push_back(rw);
        t += 0.3;
    }
    e.start_time(at(start));
    e.end_time(at(t));
    e.words(ws);
    e.confidence(0.9);
    return e;
}

msg::GestureEvent gesture(const std::string& symbol, const std::string& cls, double start, double end,
                          std::vector<msg::Parameter> params = {})
{
    msg::GestureEvent g;
    g.event_id(new_id("g"));
    g.symbol(symbol);
    g.start_time(at(start));
    g.end_time(at(end));
    params.push_back(msg::word_parameter("class", cls));
    g.parameters(params);
    return g;
}

msg::GestureEvent point(double start, double end, double x, double y)
{
    return gesture("PTI", "Point", start, end, {msg::point_parameter("target", x, y)});
}

msg::GestureEvent two_hands(double start, double end, double x0, double y0, double x1, double y1)
{
    msg::Parameter corners = msg::point_parameter("corners", x0, y0);  // and a second point:
    corners.kind(msg::PARAMETER_POINTS);
    corners.points().push_back(msg::point_parameter("corners", x1, y1).points().front());
    return gesture("PT2", "Point", start, end, {corners});
}

msg::GestureEvent waive(const std::string& symbol, double start, double end, double speed)
{
    return gesture(symbol, "Waive", start, end,
                   {msg::word_parameter("direction", symbol == "WVF" ? "forward" : "backward"),
                    msg::scalar_parameter("speed", speed)});
}

double scalar(const msg::PrimitiveCall& c, const std::string& name)
{
    for (const auto& p : c.parameters()) {
        if (p.name() == name) {
            return p.values().at(0);
        }
    }
    ADD_FAILURE() << c.primitive() << " has no " << name;
    return 0;
}
msg::Point3 point_of(const msg::PrimitiveCall& c, const std::string& name)
{
    for (const auto& p : c.parameters()) {
        if (p.name() == name) {
            return p.points().at(0);
        }
    }
    ADD_FAILURE() << c.primitive() << " has no " << name;
    return {};
}

class InterpreterTest : public ::testing::Test {
protected:
    InterpreterTest() : interp_(Semantics::load(std::string(PBI_SOURCE_DIR) + "/deploy/semantics.xml"), config(), out_) {}
    static InterpreterConfig config()
    {
        InterpreterConfig c;
        c.binding_window = 1.5;
        c.gesture_latency = 0.5;
        c.robots = {{"cye", {"cye"}}, {"yellow", {"yellow"}}};
        c.id_prefix = "t-";
        return c;
    }
    // One request, the only one so far; and its interpretation understood.
    const msg::TaskRequest& only_request()
    {
        EXPECT_EQ(out_.requests.size(), 1u);
        EXPECT_FALSE(out_.interpretations.empty());
        if (!out_.interpretations.empty()) {
            EXPECT_TRUE(out_.interpretations.back().understood()) << out_.interpretations.back().reason();
            EXPECT_EQ(out_.interpretations.back().request_id(), out_.requests.back().request_id());
        }
        static msg::TaskRequest none;
        return out_.requests.empty() ? none : out_.requests.back();
    }
    std::string last_reason()
    {
        if (out_.interpretations.empty()) {
            return "(none)";
        }
        EXPECT_FALSE(out_.interpretations.back().understood());
        return out_.interpretations.back().reason();
    }

    Recorder out_;
    Interpreter interp_;
};

// ---- Row 1: "Stop" or two 'Closed' fists -> Stop(), high

TEST_F(InterpreterTest, Row1SpokenStopIsHighPriority)
{
    interp_.on_speech(speech("stop", "stop", 0), at(0.5));
    const auto& q = only_request();
    EXPECT_EQ(q.task(), "Stop");
    EXPECT_EQ(q.priority(), 10);
    EXPECT_EQ(q.action(), msg::TASK_EXECUTE);
    ASSERT_EQ(q.primitives().size(), 1u);
    EXPECT_EQ(q.primitives()[0].primitive(), "Stop");
    EXPECT_EQ(q.source(), "voice");
    EXPECT_EQ(q.robot_id(), "cye");
    EXPECT_EQ(out_.interpretations.back().rule(), "stop");
}

TEST_F(InterpreterTest, Row1TwoClosedFistsStopAtOnce)
{
    interp_.on_gesture(gesture("GP2", "Grasp", 0, 0.5), at(0.7));
    const auto& q = only_request();
    EXPECT_EQ(q.task(), "Stop");
    EXPECT_EQ(q.priority(), 10);
    EXPECT_EQ(q.source(), "gesture");
    EXPECT_EQ(out_.interpretations.back().gesture_event_ids().size(), 1u);
}

TEST_F(InterpreterTest, OneClosedFistIsNoCommand)
{
    interp_.on_gesture(gesture("GPW", "Grasp", 0, 0.5), at(0.7));
    EXPECT_TRUE(out_.requests.empty());
}

// ---- Row 2: "Go" + deictic + 'Point' -> Goto(P), medium

TEST_F(InterpreterTest, Row2PointBeforeGoThere)
{
    interp_.on_gesture(point(0.0, 0.8, 1.2, 0.4), at(1.0));
    EXPECT_TRUE(out_.requests.empty());  // a point alone is no command
    interp_.on_speech(speech("goto_deictic", "go there", 1.0), at(1.8));
    const auto& q = only_request();
    EXPECT_EQ(q.task(), "Goto");
    EXPECT_EQ(q.priority(), 5);
    EXPECT_EQ(q.postcondition(), "position");
    EXPECT_EQ(q.source(), "voice+gesture");
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "position").x(), 1.2);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "position").y(), 0.4);
    EXPECT_EQ(out_.interpretations.back().summary(), "Goto (1.20, 0.40)");
}

TEST_F(InterpreterTest, Row2PointAfterTheWordWithinTheWindow)
{
    interp_.on_speech(speech("goto_deictic", "go there", 0.0), at(0.7));
    EXPECT_TRUE(out_.requests.empty());
    EXPECT_EQ(interp_.waiting(), 1u);
    interp_.on_gesture(point(1.2, 1.8, -0.5, 2.0), at(2.0));  // 0.9 s after "there" ends
    const auto& q = only_request();
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "position").x(), -0.5);
    EXPECT_EQ(interp_.waiting(), 0u);
}

TEST_F(InterpreterTest, Row2BindsTheNearestPointToTheDeicticWord)
{
    // "there" is 0.6..0.9 s: the first point ends 1.2 s before it, the second 0.1 s.
    interp_.on_gesture(point(-1.4, -0.6, 9, 9), at(-0.4));
    interp_.on_gesture(point(0.0, 0.5, 2, 1), at(0.6));
    interp_.on_speech(speech("goto_deictic", "go to there", 0.0), at(1.0));
    const auto& q = only_request();
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "position").x(), 2);
}

TEST_F(InterpreterTest, Row2GoThereWithoutAPointIsRefusedAfterTheWindow)
{
    interp_.on_speech(speech("goto_deictic", "go there", 0.0), at(0.7));
    interp_.tick(at(2.0));
    EXPECT_TRUE(out_.interpretations.empty());  // still waiting: 0.6 + 1.5 + 0.5 s
    EXPECT_EQ(interp_.next_deadline(), at(0.6 + 1.5 + 0.5));
    interp_.tick(at(2.7));
    EXPECT_TRUE(out_.requests.empty());
    EXPECT_EQ(last_reason(), "'go there' without a pointing gesture");
    EXPECT_EQ(out_.interpretations.back().rule(), "goto_deictic");
}

TEST_F(InterpreterTest, Row2APointOutsideTheWindowDoesNotBind)
{
    interp_.on_gesture(point(-3.0, -2.0, 1, 1), at(-1.9));  // 2.3 s before "there"
    interp_.on_speech(speech("goto_deictic", "go there", 0.0), at(0.7));
    interp_.tick(at(5));
    EXPECT_TRUE(out_.requests.empty());
    EXPECT_EQ(last_reason(), "'go there' without a pointing gesture");
}

TEST_F(InterpreterTest, Row2EachPointBindsOneCommand)
{
    interp_.on_gesture(point(0.0, 0.5, 1, 1), at(0.6));
    interp_.on_speech(speech("goto_deictic", "go there", 0.5), at(1.2));
    interp_.on_speech(speech("goto_deictic", "go there", 1.5), at(2.2));  // same point, already used
    EXPECT_EQ(out_.requests.size(), 1u);
    interp_.on_gesture(point(2.0, 2.5, 3, -1), at(2.6));
    ASSERT_EQ(out_.requests.size(), 2u);
    EXPECT_DOUBLE_EQ(point_of(out_.requests[1].primitives().at(0), "position").x(), 3);
}

TEST_F(InterpreterTest, GoThisWayIsADirection)
{
    interp_.on_gesture(point(0.0, 0.5, 1, 2), at(0.6));
    interp_.on_speech(speech("move_deictic", "go this way", 0.3), at(1.3));
    const auto& q = only_request();
    EXPECT_EQ(q.postcondition(), "direction");
    EXPECT_EQ(q.primitives().at(0).primitive(), "Goto");
}

// ---- Row 3: "Go" or "Move" + direction -> Move(v), medium

TEST_F(InterpreterTest, Row3MoveInADirection)
{
    interp_.on_speech(speech("move_direction", "go forward", 0), at(1));
    EXPECT_DOUBLE_EQ(scalar(only_request().primitives().at(0), "velocity"), 0.3);
    EXPECT_EQ(only_request().task(), "Move");
    EXPECT_EQ(only_request().priority(), 5);
    out_ = {};
    interp_.on_speech(speech("move_direction", "move back", 2), at(3));
    EXPECT_DOUBLE_EQ(scalar(only_request().primitives().at(0), "velocity"), -0.2);
    out_ = {};
    interp_.on_speech(speech("move_direction", "go right", 4), at(5));
    const auto& q = only_request();
    ASSERT_EQ(q.primitives().size(), 2u);
    EXPECT_EQ(q.primitives()[0].primitive(), "Turn");
    EXPECT_LT(scalar(q.primitives()[0], "angular_velocity"), 0);  // clockwise
    EXPECT_EQ(q.primitives()[1].primitive(), "Move");
    out_ = {};
    interp_.on_speech(speech("move_direction", "go left", 6), at(7));
    EXPECT_GT(scalar(only_request().primitives().at(0), "angular_velocity"), 0);
}

// ---- Row 4: 'Waive' or "Go" + 'Waive' -> Move(v), medium

TEST_F(InterpreterTest, Row4AWaiveAloneMovesAtItsSpeed)
{
    interp_.on_gesture(waive("WVF", 0, 1.2, 0.35), at(1.4));
    const auto& q = only_request();
    EXPECT_EQ(q.task(), "Move");
    EXPECT_EQ(q.priority(), 5);
    EXPECT_DOUBLE_EQ(scalar(q.primitives().at(0), "velocity"), 0.35);
    EXPECT_EQ(q.source(), "gesture");
}

TEST_F(InterpreterTest, Row4BeckoningMovesBackClampedToTheLimit)
{
    interp_.on_gesture(waive("WVB", 0, 1.2, 0.9), at(1.4));
    EXPECT_DOUBLE_EQ(scalar(only_request().primitives().at(0), "velocity"), -0.5);
}

TEST_F(InterpreterTest, Row4GoWithAWaiveThatFollows)
{
    interp_.on_speech(speech("move", "go", 0), at(0.5));
    EXPECT_TRUE(out_.requests.empty());
    interp_.on_gesture(waive("WVB", 0.2, 1.4, 0.2), at(1.6));
    const auto& q = only_request();
    EXPECT_DOUBLE_EQ(scalar(q.primitives().at(0), "velocity"), -0.2);
    EXPECT_EQ(q.source(), "voice+gesture");
    EXPECT_EQ(out_.interpretations.back().rule(), "move_waive_backward_voice");
}

TEST_F(InterpreterTest, Row4GoAfterTheWaiveIsNotSentTwice)
{
    interp_.on_gesture(waive("WVF", 0, 1.0, 0.3), at(1.2));
    interp_.on_speech(speech("move", "go", 0.8), at(1.4));
    EXPECT_EQ(out_.requests.size(), 1u);
    ASSERT_EQ(out_.interpretations.size(), 2u);
    EXPECT_TRUE(out_.interpretations[1].understood());
    EXPECT_EQ(out_.interpretations[1].request_id(), out_.requests[0].request_id());
}

TEST_F(InterpreterTest, Row4AWaiveTooLongBeforeGoIsNotJoined)
{
    interp_.on_gesture(waive("WVF", 0, 1.0, 0.3), at(1.2));
    interp_.on_speech(speech("move", "go", 2.6), at(3.0));  // 1.6 s after the waive ended
    interp_.on_gesture(waive("WVB", 2.7, 3.4, 0.2), at(3.5));
    ASSERT_EQ(out_.requests.size(), 2u);
    EXPECT_EQ(out_.requests[1].source(), "voice+gesture");
    EXPECT_DOUBLE_EQ(scalar(out_.requests[1].primitives().at(0), "velocity"), -0.2);
}

TEST_F(InterpreterTest, Row4GoWithoutAWaiveIsRefused)
{
    interp_.on_speech(speech("move", "go", 0), at(0.5));
    interp_.tick(at(10));
    EXPECT_EQ(last_reason(), "'go' without a waive");
}

// ---- Rows 5-7

TEST_F(InterpreterTest, Row5GoHome)
{
    interp_.on_speech(speech("go_home", "go home", 0), at(1));
    EXPECT_EQ(only_request().task(), "GoHome");
    EXPECT_EQ(only_request().priority(), 5);
    EXPECT_EQ(only_request().primitives().at(0).primitive(), "GoHome");
}

TEST_F(InterpreterTest, Row6VacuumOnAndOff)
{
    interp_.on_speech(speech("vacuum", "vacuum on", 0), at(1));
    EXPECT_EQ(only_request().primitives().at(0).parameters().at(0).word(), "on");
    EXPECT_EQ(only_request().priority(), 5);
    out_ = {};
    interp_.on_speech(speech("vacuum", "vacuum off", 2), at(3));
    EXPECT_EQ(only_request().primitives().at(0).parameters().at(0).word(), "off");
    EXPECT_EQ(out_.interpretations.back().summary(), "Vacuum off");
}

TEST_F(InterpreterTest, Row7TurnAndTurnRight)
{
    interp_.on_speech(speech("turn", "turn", 0), at(1));
    EXPECT_GT(scalar(only_request().primitives().at(0), "angular_velocity"), 0);
    EXPECT_EQ(only_request().task(), "Turn");
    EXPECT_EQ(only_request().priority(), 5);
    out_ = {};
    interp_.on_speech(speech("turn", "turn right", 2), at(3));
    EXPECT_LT(scalar(only_request().primitives().at(0), "angular_velocity"), 0);
    out_ = {};
    interp_.on_speech(speech("turn", "turn left", 4), at(5));
    EXPECT_GT(scalar(only_request().primitives().at(0), "angular_velocity"), 0);
    out_ = {};
    interp_.on_gesture(gesture("TNO", "Turn", 6, 7, {msg::scalar_parameter("rate", -1.2)}), at(7.2));
    EXPECT_DOUBLE_EQ(scalar(only_request().primitives().at(0), "angular_velocity"), -1.2);
}

// ---- Row 8: "Cover Area" + two 'Point's -> AreaCoverage(P1, P2), medium

TEST_F(InterpreterTest, Row8CoverThisAreaWithTwoHands)
{
    interp_.on_gesture(two_hands(0.0, 1.0, 0.5, -1.0, 2.5, 1.0), at(1.2));
    interp_.on_speech(speech("cover_area", "cover this area", 0.5), at(1.6));
    const auto& q = only_request();
    EXPECT_EQ(q.task(), "AreaCoverage");
    EXPECT_EQ(q.priority(), 5);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "p0").x(), 0.5);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "p0").y(), -1.0);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "p1").x(), 2.5);
    EXPECT_DOUBLE_EQ(point_of(q.primitives().at(0), "p1").y(), 1.0);
}

TEST_F(InterpreterTest, Row8OneHandPointingIsNotAnArea)
{
    interp_.on_gesture(point(0.0, 1.0, 1, 1), at(1.2));
    interp_.on_speech(speech("cover_area", "cover this area", 0.5), at(1.6));
    interp_.tick(at(10));
    EXPECT_TRUE(out_.requests.empty());
    EXPECT_EQ(last_reason(), "'cover this area' without two hands pointing at the corners");
}

// ---- Rows 9-11: programming mode, low

TEST_F(InterpreterTest, Rows9To11ProgramCompleteExecute)
{
    interp_.on_speech(speech("program", "program one", 0), at(1));
    auto q = only_request();
    EXPECT_EQ(q.action(), msg::TASK_START_PROGRAMMING);
    EXPECT_EQ(q.program_name(), "one");
    EXPECT_EQ(q.priority(), 3);
    EXPECT_EQ(interp_.recording("cye"), "one");
    out_ = {};
    interp_.on_speech(speech("program", "program two", 1), at(2));
    EXPECT_EQ(last_reason(), "'program two' while recording program 'one' (say complete first)");
    interp_.on_speech(speech("complete", "complete program two", 2), at(3));
    EXPECT_EQ(last_reason(), "'complete program two' while recording program 'one'");
    EXPECT_TRUE(out_.requests.empty());
    interp_.on_speech(speech("complete", "complete", 3), at(4));
    q = only_request();
    EXPECT_EQ(q.action(), msg::TASK_FINISH_PROGRAMMING);
    EXPECT_EQ(q.program_name(), "one");
    EXPECT_EQ(q.priority(), 3);
    EXPECT_EQ(interp_.recording("cye"), "");
    out_ = {};
    interp_.on_speech(speech("complete", "complete", 4), at(5));
    EXPECT_EQ(last_reason(), "'complete' while no program is being recorded");
    interp_.on_speech(speech("execute_program", "execute program one", 5), at(6));
    q = only_request();
    EXPECT_EQ(q.action(), msg::TASK_EXECUTE_PROGRAM);
    EXPECT_EQ(q.program_name(), "one");
    EXPECT_EQ(q.priority(), 3);
}

TEST_F(InterpreterTest, ExecutingAProgramTheLibraryLacksIsRefusedByName)
{
    static msg::Program one;
    one.name("one");
    interp_.set_program_lookup([](const std::string& n) { return n == "one" ? &one : nullptr; });
    interp_.on_speech(speech("execute_program", "execute program two", 0), at(1));
    EXPECT_EQ(last_reason(), "'execute program two': no program 'two' in the library");
}

TEST_F(InterpreterTest, AdjustmentsDuringAProgramAreKeptAsARevisionWhenTheUserSaysSo)
{
    msg::Program one;
    one.name("one");
    one.revision(1);
    one.primitives({msg::primitive_call("Goto", {msg::point_parameter("position", 1, 0)}),
                    msg::primitive_call("Goto", {msg::point_parameter("position", 4, 0)})});
    interp_.set_program_lookup([&](const std::string& n) { return n == "one" ? &one : nullptr; });
    interp_.on_speech(speech("execute_program", "execute program one", 0), at(1));
    const std::string exec = out_.requests.back().request_id();
    auto status = [&](std::size_t next, bool running) {
        msg::ArbitrationStatus s;
        s.robot_id("cye");
        msg::TaskSummary t;
        t.request_id(exec);
        t.program_name("one");
        t.next_primitive(static_cast<uint32_t>(next));
        t.primitive_count(2);
        if (running) {
            s.running({t});
        } else {
            s.suspended({t});
        }
        interp_.on_task_status(s);
    };
    status(0, true);
    status(1, true);  // on the second Goto the user waives around the obstacle
    interp_.on_gesture(waive("WVB", 2, 3, 0.2), at(3.1));
    status(1, false);  // suspended by the Move
    interp_.on_speech(speech("stop", "stop", 4), at(4.5));  // a Stop is no adjustment
    interp_.on_task_status(msg::ArbitrationStatus());        // another robot's: ignored
    status(1, true);
    msg::ArbitrationStatus idle;
    idle.robot_id("cye");
    interp_.on_task_status(idle);  // the program finished
    interp_.on_speech(speech("move_direction", "go forward", 6), at(6.5));  // after it: not kept
    out_.interpretations.clear();
    interp_.on_speech(speech("complete", "complete program one", 7), at(8));
    ASSERT_EQ(out_.saved.size(), 1u);
    const auto& p = out_.saved[0].primitives();
    ASSERT_EQ(p.size(), 3u);
    EXPECT_DOUBLE_EQ(point_of(p[0], "position").x(), 1);
    EXPECT_EQ(p[1].primitive(), "Move");
    EXPECT_DOUBLE_EQ(scalar(p[1], "velocity"), -0.2);
    EXPECT_DOUBLE_EQ(point_of(p[2], "position").x(), 4);
    EXPECT_EQ(out_.interpretations.back().summary(), "keeping 1 adjustments of program one: 3 primitives");
    // Once kept, saying it again has nothing to keep.
    interp_.on_speech(speech("complete", "complete program one", 9), at(10));
    EXPECT_EQ(last_reason(), "'complete program one' while no program is being recorded");
}

// The waive comes before this service has seen the status of the program's second Goto
// (statuses and gestures travel on different topics): the adjustment goes where the
// arbiter's status shows the program when it took the Move, not where it was last seen.
TEST_F(InterpreterTest, AnAdjustmentIsPlacedWhereTheArbiterTookIt)
{
    msg::Program one;
    one.name("one");
    one.primitives({msg::primitive_call("Goto", {msg::point_parameter("position", 1, 0)}),
                    msg::primitive_call("Goto", {msg::point_parameter("position", 4, 0)})});
    interp_.set_program_lookup([&](const std::string& n) { return n == "one" ? &one : nullptr; });
    interp_.on_speech(speech("execute_program", "execute program one", 0), at(1));
    const std::string exec = out_.requests.back().request_id();
    auto summary = [](const std::string& id, std::size_t next) {
        msg::TaskSummary t;
        t.request_id(id);
        t.next_primitive(static_cast<uint32_t>(next));
        return t;
    };
    msg::ArbitrationStatus first;
    first.robot_id("cye");
    first.running({summary(exec, 0)});
    interp_.on_task_status(first);  // the last this service saw: the first Goto
    interp_.on_gesture(waive("WVB", 2, 3, 0.2), at(3.1));
    const std::string move = out_.requests.back().request_id();
    ASSERT_NE(move, exec);
    msg::ArbitrationStatus taken;  // the arbiter took the Move during the second Goto
    taken.robot_id("cye");
    taken.last_request_id(move);
    taken.running({summary(move, 0)});
    taken.suspended({summary(exec, 1)});
    interp_.on_task_status(taken);
    msg::ArbitrationStatus resumed;  // later statuses do not move it again
    resumed.robot_id("cye");
    resumed.running({summary(exec, 1)});
    interp_.on_task_status(resumed);
    interp_.on_speech(speech("complete", "complete program one", 7), at(8));
    ASSERT_EQ(out_.saved.size(), 1u);
    const auto& p = out_.saved[0].primitives();
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(p[0].primitive(), "Goto");
    EXPECT_EQ(p[1].primitive(), "Move") << "placed where the program was last seen, not where the arbiter took it";
    EXPECT_EQ(p[2].primitive(), "Goto");
}

TEST_F(InterpreterTest, AProgramRunWithoutAdjustmentsHasNothingToKeep)
{
    msg::Program one;
    one.name("one");
    interp_.set_program_lookup([&](const std::string& n) { return n == "one" ? &one : nullptr; });
    interp_.on_speech(speech("execute_program", "execute program one", 0), at(1));
    interp_.on_speech(speech("complete", "complete", 2), at(3));
    EXPECT_EQ(last_reason(), "'complete': program one ran without adjustments, nothing to keep");
    EXPECT_TRUE(out_.saved.empty());
}

// ---- Addressing

TEST_F(InterpreterTest, ANamedRobotIsAddressedAndStaysAddressed)
{
    interp_.on_speech(speech("go_home", "yellow robot go home", 0), at(1));
    EXPECT_EQ(only_request().robot_id(), "yellow");
    out_ = {};
    interp_.on_speech(speech("stop", "stop", 2), at(3));
    EXPECT_EQ(only_request().robot_id(), "yellow");
    out_ = {};
    interp_.on_gesture(gesture("GP2", "Grasp", 4, 4.5), at(4.6));
    EXPECT_EQ(only_request().robot_id(), "yellow");
    out_ = {};
    interp_.on_speech(speech("stop", "cye stop", 5), at(6));
    EXPECT_EQ(only_request().robot_id(), "cye");
    out_ = {};
    interp_.on_speech(speech("stop", "green robot stop", 7), at(8));
    EXPECT_TRUE(out_.requests.empty());
    EXPECT_EQ(last_reason(), "'green robot stop': no robot called 'green'");
    EXPECT_EQ(interp_.addressed(), "cye");
}

TEST_F(InterpreterTest, ProgrammingModeIsPerRobot)
{
    interp_.on_speech(speech("program", "program one", 0), at(1));
    interp_.on_speech(speech("stop", "yellow stop", 1), at(2));
    interp_.on_speech(speech("program", "program two", 2), at(3));  // yellow now
    ASSERT_EQ(out_.requests.size(), 3u);
    EXPECT_EQ(out_.requests[2].robot_id(), "yellow");
    EXPECT_EQ(interp_.recording("cye"), "one");
    EXPECT_EQ(interp_.recording("yellow"), "two");
}

// ---- Refusals and suggestion answers

TEST_F(InterpreterTest, RejectedSpeechAndUnknownParsesAreReportedNotSent)
{
    msg::SpeechEvent e = speech("", "make coffee", 0);
    e.accepted(false);
    interp_.on_speech(e, at(1));
    EXPECT_EQ(last_reason(), "'make coffee' is outside the grammar (speech rejected it)");
    interp_.on_speech(speech("dance", "dance", 1), at(2));
    EXPECT_EQ(last_reason(), "no rule for 'dance' (parse 'dance')");
    interp_.on_speech(speech("vacuum", "vacuum", 2), at(3));  // no on/off
    EXPECT_EQ(last_reason(), "no rule for 'vacuum' (parse 'vacuum')");
    EXPECT_TRUE(out_.requests.empty());
}

TEST_F(InterpreterTest, APointWithoutATargetIsRefusedNamingIt)
{
    interp_.on_gesture(gesture("PTI", "Point", 0, 0.5), at(0.6));  // did not hit the floor
    interp_.on_speech(speech("goto_deictic", "go there", 0.3), at(1.0));
    interp_.tick(at(10));
    EXPECT_EQ(last_reason(), "'go there' without a pointing gesture");
}

TEST_F(InterpreterTest, YesAnswersTheOpenSuggestion)
{
    interp_.on_speech(speech("accept", "yes", 0), at(1));
    EXPECT_EQ(last_reason(), "'yes' but no suggestion is open");
    msg::Suggestion s;
    s.robot_id("cye");
    s.suggestion_id("sg-1");
    s.program_name("one");
    interp_.on_suggestion(s);
    interp_.on_speech(speech("accept", "accept", 1), at(2));
    ASSERT_EQ(out_.responses.size(), 1u);
    EXPECT_EQ(out_.responses[0].suggestion_id(), "sg-1");
    EXPECT_EQ(out_.responses[0].answer(), msg::SUGGESTION_ACCEPT);
    EXPECT_EQ(out_.responses[0].responder(), "voice");
    interp_.on_suggestion(s);
    interp_.on_speech(speech("decline", "no", 2), at(3));
    ASSERT_EQ(out_.responses.size(), 2u);
    EXPECT_EQ(out_.responses[1].answer(), msg::SUGGESTION_DECLINE);
    EXPECT_TRUE(out_.requests.empty());
    // "one or three?": a yes does not guess; a no declines them both.
    for (const char* name : {"one", "three"}) {
        msg::SuggestionCandidate c;
        c.program_name(name);
        s.candidates().push_back(c);
    }
    s.suggestion_id("sg-2");
    interp_.on_suggestion(s);
    interp_.on_speech(speech("accept", "yes", 3), at(4));
    EXPECT_EQ(last_reason(), "'yes' but the suggestion names 2 programs (one or three): pick one in the GUI, or say no");
    EXPECT_EQ(out_.responses.size(), 2u);
    interp_.on_speech(speech("decline", "no", 4), at(5));
    ASSERT_EQ(out_.responses.size(), 3u);
    EXPECT_EQ(out_.responses[2].suggestion_id(), "sg-2");
    EXPECT_EQ(out_.responses[2].answer(), msg::SUGGESTION_DECLINE);
}

TEST_F(InterpreterTest, RequestIdsAreUnique)
{
    for (int i = 0; i < 5; ++i) {
        interp_.on_speech(speech("stop", "stop", i), at(i + 0.5));
    }
    std::set<std::string> ids;
    for (const auto& q : out_.requests) {
        ids.insert(q.request_id());
    }
    EXPECT_EQ(ids.size(), 5u);
}

}  // namespace
}  // namespace pbi::interpretation
