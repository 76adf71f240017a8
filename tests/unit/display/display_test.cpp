#include "display_service/core.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pbi_idl/parameters.hpp>

namespace pbi::display_service {
namespace {

using json = nlohmann::json;

struct Captured : Outputs {
    std::vector<msg::TaskRequest> tasks;
    std::vector<msg::ProgramCommand> programs;
    std::vector<msg::SuggestionResponse> responses;
    void task(const msg::TaskRequest& r) override { tasks.push_back(r); }
    void program(const msg::ProgramCommand& c) override { programs.push_back(c); }
    void response(const msg::SuggestionResponse& r) override { responses.push_back(r); }
};

struct Core : ::testing::Test {
    web::Hub hub;
    Captured out;
    int64_t now = 1'700'000'000'000'000'000;
    DisplayConfig config;
    std::unique_ptr<DisplayCore> core;
    void SetUp() override { make(); }
    void make() { core = std::make_unique<DisplayCore>(config, hub, out, [this] { return now; }, "disp"); }
    json send(const std::string& text) { return json::parse(core->on_client_message("gui-1", text))["data"]; }
};

TEST_F(Core, AClickIsAGotoOfMediumPriorityFromTheGui)
{
    const json r = send(R"({"op":"goto","robot":"cye","x":1.25,"y":-0.5})");
    ASSERT_TRUE(r["ok"]) << r;
    ASSERT_EQ(out.tasks.size(), 1u);
    const auto& q = out.tasks[0];
    EXPECT_EQ(q.robot_id(), "cye");
    EXPECT_EQ(q.task(), "Goto");
    EXPECT_EQ(q.priority(), 5);  // Table 5: Medium; Figure 11 uses 5 for it
    EXPECT_EQ(q.source(), "gui");
    EXPECT_EQ(q.action(), msg::TASK_EXECUTE);
    EXPECT_EQ(q.stamp(), now);
    ASSERT_EQ(q.primitives().size(), 1u);
    EXPECT_EQ(q.primitives()[0].primitive(), "Goto");
    EXPECT_EQ(q.primitives()[0].parameters()[0].name(), "position");
    EXPECT_DOUBLE_EQ(q.primitives()[0].parameters()[0].points()[0].x(), 1.25);
    EXPECT_DOUBLE_EQ(q.primitives()[0].parameters()[0].points()[0].y(), -0.5);
    EXPECT_EQ(r["id"], q.request_id());
    send(R"({"op":"goto","robot":"cye","x":0,"y":0})");
    EXPECT_NE(out.tasks[1].request_id(), q.request_id());
}

TEST_F(Core, StopIsHighAndMoveCarriesVelocityAndDuration)
{
    ASSERT_TRUE(send(R"({"op":"stop","robot":"cye"})")["ok"]);
    ASSERT_TRUE(send(R"({"op":"move","robot":"cye","velocity":-0.2,"duration":2})")["ok"]);
    ASSERT_EQ(out.tasks.size(), 2u);
    EXPECT_EQ(out.tasks[0].priority(), 10);
    EXPECT_EQ(out.tasks[0].primitives()[0].primitive(), "Stop");
    const auto& m = out.tasks[1].primitives()[0];
    EXPECT_EQ(m.primitive(), "Move");
    EXPECT_EQ(m.parameters()[0].name(), "velocity");
    EXPECT_DOUBLE_EQ(m.parameters()[0].values()[0], -0.2);
    EXPECT_DOUBLE_EQ(m.parameters()[1].values()[0], 2.0);
}

TEST_F(Core, BadMessagesAreRefusedWithTheReasonAndSendNothing)
{
    auto expect_refused = [&](const std::string& text, const std::string& why) {
        const json r = send(text);
        EXPECT_FALSE(r["ok"]) << text;
        EXPECT_NE(r.value("error", "").find(why), std::string::npos) << r;
    };
    expect_refused("not json", "not JSON");
    expect_refused("[1]", "expected a JSON object");
    expect_refused(R"({"op":"fly"})", "unknown op \"fly\"");
    expect_refused(R"({"op":"goto","robot":"cye","x":1})", "missing field 'y'");
    expect_refused(R"({"op":"goto","robot":"cye","x":"a","y":1})", "field 'x' must be a finite number");
    expect_refused(R"({"op":"goto","x":1,"y":1})", "missing field 'robot'");
    expect_refused(R"({"op":"move","robot":"cye","velocity":0.1,"duration":99})", "field 'duration'");
    expect_refused(R"({"op":"save_program","name":"p","primitives":[]})", "non-empty array");
    expect_refused(R"({"op":"save_program","name":"p","primitives":[{"primitive":"Goto","bogus":1}]})",
                   "unknown field 'primitives[0].bogus'");
    expect_refused(R"({"op":"respond","robot":"cye","suggestion_id":"s","answer":"maybe"})", "\"maybe\"");
    EXPECT_TRUE(out.tasks.empty());
    EXPECT_TRUE(out.programs.empty());
    EXPECT_TRUE(out.responses.empty());
}

TEST_F(Core, TheEditorSavesAProgramCommandWithTheStepsAsGiven)
{
    msg::RobotCapabilities caps;
    caps.robot_id("cye");
    caps.robot_kind("mobile-vacuum");
    core->on_capabilities(caps);
    const json r = send(R"({"op":"save_program","robot":"cye","name":"three","primitives":[
        {"primitive":"Goto","parameters":[{"name":"position","kind":"PARAMETER_POINT","points":[{"x":1,"y":2,"z":0}]}]},
        {"primitive":"Vacuum","parameters":[{"name":"state","kind":"PARAMETER_WORD","word":"on"}]},
        {"primitive":"GoHome"}]})");
    ASSERT_TRUE(r["ok"]) << r;
    ASSERT_EQ(out.programs.size(), 1u);
    const auto& c = out.programs[0];
    EXPECT_EQ(c.action(), msg::PROGRAM_SAVE);
    EXPECT_EQ(c.source(), "gui");
    EXPECT_EQ(c.target().name(), "three");
    EXPECT_EQ(c.target().robot_kind(), "mobile-vacuum");
    EXPECT_EQ(c.target().author(), "gui-1");
    ASSERT_EQ(c.target().primitives().size(), 3u);
    EXPECT_EQ(c.target().primitives()[0].parameters()[0].points()[0].y(), 2.0);
    EXPECT_EQ(c.target().primitives()[1].parameters()[0].word(), "on");
    EXPECT_EQ(c.target().primitives()[2].primitive(), "GoHome");
}

msg::Suggestion suggestion(const std::string& id)
{
    msg::Suggestion s;
    s.robot_id("cye");
    s.suggestion_id(id);
    s.program_name("one");
    s.state(1);
    s.confidence(0.8);
    s.remaining({msg::primitive_call("Goto", {msg::point_parameter("position", 1.0, 0.5)})});
    return s;
}

TEST_F(Core, ASuggestionShowsWithItsGhostAndAnAnswerClearsItForEveryone)
{
    msg::RobotState st;
    st.robot_id("cye");
    core->on_robot_state(st);
    core->on_suggestion(suggestion("s1"));
    ASSERT_TRUE(hub.state("intention/suggestion", "cye"));
    const auto ghost = hub.state("intention/ghost", "cye");
    ASSERT_TRUE(ghost);
    const json g = json::parse(*ghost);
    EXPECT_EQ(g["suggestion_id"], "s1");
    EXPECT_TRUE(g["complete"]);
    EXPECT_NEAR(g["poses"].back()[0].get<double>(), 1.0, 0.06);  // the Goto's target
    EXPECT_NEAR(g["poses"].back()[1].get<double>(), 0.5, 0.06);

    // An answer for another suggestion changes nothing.
    msg::SuggestionResponse other;
    other.robot_id("cye");
    other.suggestion_id("s0");
    core->on_response(other);
    EXPECT_TRUE(hub.state("intention/suggestion", "cye"));

    const json r = send(R"({"op":"respond","robot":"cye","suggestion_id":"s1","answer":"decline"})");
    ASSERT_TRUE(r["ok"]) << r;
    ASSERT_EQ(out.responses.size(), 1u);
    EXPECT_EQ(out.responses[0].answer(), msg::SUGGESTION_DECLINE);
    EXPECT_EQ(out.responses[0].responder(), "gui-1");
    EXPECT_EQ(out.responses[0].suggestion_id(), "s1");
    EXPECT_FALSE(hub.state("intention/suggestion", "cye"));
    EXPECT_FALSE(hub.state("intention/ghost", "cye"));
    EXPECT_TRUE(out.tasks.empty());  // run_accepted is off: declining runs nothing anyway
}

TEST_F(Core, AcceptRunsTheRemainderOnlyWhenConfigured)
{
    core->on_suggestion(suggestion("s1"));
    send(R"({"op":"respond","robot":"cye","suggestion_id":"s1","answer":"accept"})");
    EXPECT_TRUE(out.tasks.empty());
    EXPECT_EQ(out.responses.at(0).answer(), msg::SUGGESTION_ACCEPT);

    config.run_accepted = true;
    make();
    core->on_suggestion(suggestion("s2"));
    const json r = send(R"({"op":"respond","robot":"cye","suggestion_id":"s2","answer":"accept"})");
    ASSERT_EQ(out.tasks.size(), 1u) << r;
    EXPECT_EQ(out.tasks[0].source(), "suggestion");
    EXPECT_EQ(out.tasks[0].priority(), 3);
    EXPECT_EQ(out.tasks[0].primitives()[0].primitive(), "Goto");
}

TEST_F(Core, AnAcceptPicksOneOfTheCandidatesAndAnUnknownOneIsRefused)
{
    config.run_accepted = true;
    make();
    msg::Suggestion s = suggestion("s3");
    for (const auto& [name, x] : {std::pair{"one", 1.0}, std::pair{"three", 2.5}}) {
        msg::SuggestionCandidate c;
        c.program_name(name);
        c.state(1);
        c.confidence(0.5);
        c.remaining({msg::primitive_call("Goto", {msg::point_parameter("position", x, 0.5)})});
        s.candidates().push_back(c);
    }
    core->on_suggestion(s);
    const json bad = send(R"({"op":"respond","robot":"cye","suggestion_id":"s3","answer":"accept","program":"two"})");
    EXPECT_FALSE(bad["ok"]);
    EXPECT_EQ(bad.value("error", ""), "field 'program': \"two\" is not a candidate of suggestion \"s3\" (one, three)");
    EXPECT_TRUE(out.responses.empty());
    EXPECT_TRUE(hub.state("intention/suggestion", "cye")) << "a refused answer leaves it shown";
    const json r = send(R"({"op":"respond","robot":"cye","suggestion_id":"s3","answer":"accept","program":"three"})");
    ASSERT_TRUE(r["ok"]) << r;
    ASSERT_EQ(out.responses.size(), 1u);
    EXPECT_EQ(out.responses[0].program_name(), "three");
    ASSERT_EQ(out.tasks.size(), 1u);
    EXPECT_EQ(out.tasks[0].task(), "Suggestion three");
    EXPECT_DOUBLE_EQ(out.tasks[0].primitives()[0].parameters()[0].points()[0].x(), 2.5);
}

TEST_F(Core, TheMapGoesAsOneByteACellInBase64)
{
    msg::GridMap m;
    m.robot_id("cye");
    m.width(4);
    m.height(1);
    m.resolution(0.5);
    m.occupancy({0.0f, 0.5f, 1.0f, 0.0f});
    const json j = json::parse(DisplayCore::encode_map(m));
    // bytes 00 80 ff 00 -> "AID/" "AA==" (RFC 4648 by hand)
    EXPECT_EQ(j["cells"], "AID/AA==");
    EXPECT_EQ(j["width"], 4);
}

TEST_F(Core, TrailsKeepAPointPerSpacingAndStatesAreThrottled)
{
    for (int i = 0; i <= 100; ++i) {
        msg::RobotState st;
        st.robot_id("cye");
        st.pose().x(i * 0.01);  // 1 m in 1 cm steps
        now += 10'000'000;      // 100 Hz
        core->on_robot_state(st);
    }
    now += 1'000'000'000;
    msg::RobotState st;
    st.robot_id("cye");
    st.pose().x(1.0);
    core->on_robot_state(st);
    const json t = json::parse(*hub.state("robot/trail", "cye"));
    EXPECT_EQ(t["points"].size(), 21u);  // every 5 cm from 0 to 1 m
    EXPECT_DOUBLE_EQ(json::parse(*hub.state("robot/state", "cye"))["pose"]["x"].get<double>(), 1.0);
}

}  // namespace
}  // namespace pbi::display_service
