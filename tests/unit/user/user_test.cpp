#include <gtest/gtest.h>

#include <cmath>

#include "user/person.hpp"

namespace pbi::user {
namespace {

TEST(Scenario, ParsesEveryKindOfStep)
{
    auto s = parse_scenario({"say \"program one\"", "right PTI at 2.0 1.5 hold 1.5 saying \"go there\" after 0.6",
                             "both GPW hold 0.8", "wait until near 1.5 -0.5 0.4 timeout 30", "wait until running one",
                             "wait until suggestion", "pause 1", "place box 2 -0.2 2.3 0.4 as crate", "remove box crate"});
    ASSERT_TRUE(s) << s.error().message();
    ASSERT_EQ(s->size(), 9u);
    EXPECT_EQ((*s)[7].kind, ScenarioStep::Kind::kObstacle);
    EXPECT_EQ((*s)[7].obstacle_id, "crate");
    EXPECT_TRUE((*s)[7].present);
    EXPECT_DOUBLE_EQ((*s)[7].box[1], -0.2);
    EXPECT_DOUBLE_EQ((*s)[7].box[2], 2.3);
    EXPECT_FALSE((*s)[8].present);
    EXPECT_EQ((*s)[8].obstacle_id, "crate");
    EXPECT_EQ((*s)[0].kind, ScenarioStep::Kind::kSay);
    EXPECT_EQ((*s)[0].speech, "program one");
    EXPECT_EQ((*s)[1].kind, ScenarioStep::Kind::kHands);
    EXPECT_EQ((*s)[1].hands.symbol, "PTI");
    ASSERT_EQ((*s)[1].hands.targets.size(), 1u);
    EXPECT_DOUBLE_EQ((*s)[1].hands.targets[0].x(), 2.0);
    EXPECT_EQ((*s)[1].speech, "go there");
    EXPECT_DOUBLE_EQ((*s)[1].speech_after, 0.6);
    EXPECT_TRUE((*s)[2].speech.empty());
    EXPECT_EQ((*s)[3].condition.kind, Condition::Kind::kNear);
    EXPECT_DOUBLE_EQ((*s)[3].condition.y, -0.5);
    EXPECT_DOUBLE_EQ((*s)[3].condition.radius, 0.4);
    EXPECT_DOUBLE_EQ((*s)[3].condition.timeout, 30);
    EXPECT_EQ((*s)[4].condition.program, "one");
    EXPECT_EQ((*s)[5].condition.kind, Condition::Kind::kSuggestion);
    EXPECT_EQ((*s)[6].hands.kind, hand::ScriptStep::Kind::kPause);
}

TEST(Scenario, WaitsOnAnotherRobotAndOnTheVacuum)
{
    auto s = parse_scenario({"wait on green until idle timeout 20", "wait until vacuum on", "wait on yellow until vacuum off",
                             "wait on yellow until near 1 -2 0.3 timeout 9", "both PTI at 2.0 0.7 and 3.6 0.0 hold 1.5 "
                                                                            "saying \"cover this area\" after 0.6"});
    ASSERT_TRUE(s) << s.error().message();
    EXPECT_EQ((*s)[0].condition.robot, "green");
    EXPECT_EQ((*s)[0].condition.kind, Condition::Kind::kIdle);
    EXPECT_DOUBLE_EQ((*s)[0].condition.timeout, 20);
    EXPECT_EQ((*s)[1].condition.robot, "");
    EXPECT_EQ((*s)[1].condition.kind, Condition::Kind::kVacuum);
    EXPECT_TRUE((*s)[1].condition.vacuum_on);
    EXPECT_FALSE((*s)[2].condition.vacuum_on);
    EXPECT_EQ((*s)[2].condition.robot, "yellow");
    EXPECT_DOUBLE_EQ((*s)[3].condition.radius, 0.3);
    EXPECT_DOUBLE_EQ((*s)[3].condition.timeout, 9);
    // Two hands pointing: the left at the first corner, the right at the second.
    const auto& area = (*s)[4];
    EXPECT_TRUE(area.hands.left && area.hands.right);
    ASSERT_EQ(area.hands.targets.size(), 2u);
    EXPECT_DOUBLE_EQ(area.hands.targets[0].x(), 2.0);
    EXPECT_DOUBLE_EQ(area.hands.targets[1].y(), 0.0);
    EXPECT_EQ(area.speech, "cover this area");

    Observation o, start;
    Condition vac;
    vac.kind = Condition::Kind::kVacuum;
    EXPECT_FALSE(holds(vac, o, start)) << "no robot seen yet";
    o.robot_known = true;
    EXPECT_FALSE(holds(vac, o, start));
    o.vacuum_on = true;
    EXPECT_TRUE(holds(vac, o, start));
    vac.vacuum_on = false;
    EXPECT_FALSE(holds(vac, o, start));
}

TEST(Scenario, RefusalsQuoteTheStepAndNameItsNumber)
{
    const std::pair<const char*, const char*> bad[] = {
        {"say program one", "expected say \"words\""},
        {"say \"open", "expected say \"words\""},
        {"wait until lunch", "unknown condition 'lunch'"},
        {"wait until near 1", "expected near X Y"},
        {"wait until idle timeout -3", "expected timeout S"},
        {"right PTI at 2 1 saying go", "expected saying \"words\""},
        {"right PTI at 2 1 saying \"go there\" later", "expected after S"},
        {"right XYZ", "XYZ"},
        {"place box 1 2 3", "expected place box XMIN YMIN XMAX YMAX"},
        {"place box 3 0 1 1", "expected XMIN < XMAX"},
        {"remove box", "expected remove box ID"},
        {"wait on until idle", "expected wait on ROBOT until"},
        {"wait on green idle", "expected wait [on ROBOT] until"},
        {"wait until vacuum", "expected vacuum on|off"},
        {"wait until vacuum up", "expected vacuum on|off"},
    };
    for (const auto& [step, what] : bad) {
        auto s = parse_scenario({"pause 1", step});
        ASSERT_FALSE(s) << step;
        EXPECT_NE(s.error().message().find("step 2: scenario step '" + std::string(step) + "'"), std::string::npos)
            << s.error().message();
        EXPECT_NE(s.error().message().find(what), std::string::npos) << s.error().message();
    }
}

TEST(Scenario, Conditions)
{
    Observation o, start;
    Condition idle;
    EXPECT_FALSE(holds(idle, o, start)) << "no robot seen yet";
    o.robot_known = true;
    EXPECT_FALSE(holds(idle, o, start)) << "the arbiter has not reported on the robot yet";
    o.arbiter_known = true;
    EXPECT_TRUE(holds(idle, o, start));
    o.task_running = true;
    o.running_program = "one";
    EXPECT_FALSE(holds(idle, o, start));
    Condition running;
    running.kind = Condition::Kind::kRunning;
    running.program = "one";
    EXPECT_TRUE(holds(running, o, start));
    Condition near;
    near.kind = Condition::Kind::kNear;
    near.x = 3;
    near.y = 4;
    near.radius = 0.5;
    o.x = 3.3;
    o.y = 4.3;  // 0.42 m away
    EXPECT_TRUE(holds(near, o, start));
    o.y = 4.5;  // 0.58 m
    EXPECT_FALSE(holds(near, o, start));
    Condition suggestion;
    suggestion.kind = Condition::Kind::kSuggestion;
    o.suggestions = 2;
    start.suggestions = 2;
    EXPECT_FALSE(holds(suggestion, o, start)) << "only a suggestion after the wait began counts";
    start.suggestions = 1;
    EXPECT_TRUE(holds(suggestion, o, start));
    Condition bump;
    bump.kind = Condition::Kind::kBumper;
    o.bumps = 1;
    o.bumper = false;  // the contact is over by the time the person looks
    start.bumps = 0;
    EXPECT_TRUE(holds(bump, o, start));
    start.bumps = 1;
    o.bumper = true;  // still touching from before the wait
    EXPECT_FALSE(holds(bump, o, start));
}

// A fake clock: waiting advances it.
struct FakeTime {
    std::int64_t t = 1'000'000'000'000;
    Person::Now now()
    {
        return [this] { return t; };
    }
    Person::WaitUntil wait_until()
    {
        return [this](std::int64_t until) {
            t = std::max(t, until);
            return true;
        };
    }
};

TEST(Person, StreamsBothHandsAt60HzAndTheMicrophoneAt16kHzWithTheSpeechInside)
{
    FakeTime clock;
    Voice voice("slt", ::testing::TempDir() + "/pbi-user-test");
    auto said = voice.say("stop");
    ASSERT_TRUE(said) << said.error().message();
    std::vector<hand::HandSample> samples;
    std::vector<std::int16_t> audio;
    PersonOptions options;
    options.noise_rms = 0;  // silence but for the speech, to find it
    Person person(
        options, voice, [&](const hand::HandSample& s) { samples.push_back(s); },
        [&](const std::vector<std::int16_t>& a) { audio.insert(audio.end(), a.begin(), a.end()); },
        [](const std::string&) { return Observation{}; }, clock.now(), clock.wait_until());
    auto steps = parse_scenario({"say \"stop\"", "pause 0.5"});
    ASSERT_TRUE(steps);
    ASSERT_EQ(person.run(*steps), "");
    const std::size_t frames = samples.size() / 2;
    ASSERT_GT(frames, 30u);
    // Left, right, left, right ...; one frame every 1/60 s; the seq counts per hand.
    for (std::size_t i = 0; i < samples.size(); ++i) {
        EXPECT_EQ(samples[i].side, i % 2 == 0 ? hand::Side::kLeft : hand::Side::kRight);
        EXPECT_EQ(samples[i].seq, i / 2);
    }
    EXPECT_NEAR(static_cast<double>(samples.back().stamp_ns - samples.front().stamp_ns) / 1e9,
                static_cast<double>(frames - 1) / 60.0, 1e-3);
    // The microphone runs on the same clock: 16000 samples per 60 frames.
    EXPECT_NEAR(static_cast<double>(audio.size()), frames * 16000.0 / 60.0, 1.0);
    // The utterance starts 0.3 s in, exactly as flite rendered it.
    const std::size_t start = 16000 * 3 / 10;
    ASSERT_GT(audio.size(), start + said->size());
    for (std::size_t i = 0; i < start; ++i) ASSERT_EQ(audio[i], 0) << i;
    for (std::size_t i = 0; i < said->size(); ++i) ASSERT_EQ(audio[start + i], (*said)[i]) << i;
}

TEST(Person, AWaitOnAnotherRobotAsksTheObserverForThatRobot)
{
    FakeTime clock;
    Voice voice("slt", ::testing::TempDir() + "/pbi-user-test");
    std::vector<std::string> asked;
    Person person(
        {}, voice, [](const hand::HandSample&) {}, [](const std::vector<std::int16_t>&) {},
        [&](const std::string& robot) {
            asked.push_back(robot);
            Observation o;
            o.robot_known = true;
            o.arbiter_known = true;
            o.task_running = robot != "green";  // only green is idle
            return o;
        },
        clock.now(), clock.wait_until());
    auto steps = parse_scenario({"wait on green until idle timeout 2", "wait until idle timeout 2"});
    ASSERT_TRUE(steps);
    EXPECT_EQ(person.run(*steps), "step 2 'wait until idle timeout 2': not within 2 s");
    ASSERT_GE(asked.size(), 3u);
    EXPECT_EQ(asked[0], "green");
    EXPECT_EQ(asked[1], "green");
    EXPECT_EQ(asked[2], "");
}

TEST(Person, AWaitThatNeverHoldsFailsTheScenarioNamingTheStep)
{
    FakeTime clock;
    Voice voice("slt", ::testing::TempDir() + "/pbi-user-test");
    Person person(
        {}, voice, [](const hand::HandSample&) {}, [](const std::vector<std::int16_t>&) {},
        [](const std::string&) { return Observation{}; }, clock.now(), clock.wait_until());
    auto steps = parse_scenario({"wait until bumper timeout 2"});
    ASSERT_TRUE(steps);
    EXPECT_EQ(person.run(*steps), "step 1 'wait until bumper timeout 2': not within 2 s");
}

}  // namespace
}  // namespace pbi::user
