// pbi-interpret's entry gate, with no bus: absurd(SpeechEvent) by hand-made events, and the
// gesture lane (a user's rate, the bound on waiting gesture events) through app::EntryGate.
#include "interpret_service/entry_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <pbi_idl/pbi_finite.hpp>

#include "app/entry_gate.hpp"
#include "app/refusals.hpp"

namespace pbi::interpret_service {
namespace {

constexpr int64_t kT = 1'800'000'000'000'000'000;

msg::RecognizedWord word(int64_t start, int64_t end, double confidence = 0.9)
{
    msg::RecognizedWord w;
    w.text("go");
    w.start_time(start);
    w.end_time(end);
    w.confidence(confidence);
    return w;
}

msg::SpeechEvent utterance(int64_t start, int64_t end, std::vector<msg::RecognizedWord> words, double confidence = 0.9)
{
    msg::SpeechEvent e;
    e.start_time(start);
    e.end_time(end);
    e.words(std::move(words));
    e.confidence(confidence);
    return e;
}

TEST(InterpretEntryGate, AbsurdSpeechNamesTheFieldAndItsValue)
{
    EXPECT_EQ(absurd(utterance(kT, kT + 10, {word(kT, kT + 10)})), std::nullopt);
    EXPECT_EQ(absurd(msg::SpeechEvent()), std::nullopt);  // empty, but not impossible
    EXPECT_EQ(absurd(utterance(10, 5, {})), "end_time 5 before start_time 10");
    EXPECT_EQ(absurd(utterance(0, 1, {}, 1.5)), "confidence 1.500000 outside [0, 1]");
    EXPECT_EQ(absurd(utterance(0, 1, {}, -0.1)), "confidence -0.100000 outside [0, 1]");
    EXPECT_EQ(absurd(utterance(0, 100, {word(0, 10), word(20, 15)})), "words[1].end_time 15 before its start_time 20");
    EXPECT_EQ(absurd(utterance(0, 100, {word(0, 10, 2)})), "words[0].confidence 2.000000 outside [0, 1]");
    // A word may lie up to a minute outside its utterance, not more.
    EXPECT_EQ(absurd(utterance(kWordSlack, 2 * kWordSlack, {word(0, 2 * kWordSlack)})), std::nullopt);
    EXPECT_EQ(absurd(utterance(kWordSlack, 2 * kWordSlack, {word(-1, 10)})),
              "words[0] times [-1, 10] far outside the utterance [60000000000, 120000000000]");
    EXPECT_EQ(absurd(utterance(0, 10, {word(0, 10 + kWordSlack + 1)})),
              "words[0] times [0, 60000000011] far outside the utterance [0, 10]");
}

struct Info {
    bool valid_data = true;
};

msg::GestureEvent from(const std::string& user)
{
    msg::GestureEvent g;
    g.user_id(user);
    g.symbol("PTI");
    return g;
}

TEST(InterpretEntryGate, GestureEventsPassTheirUsersRateThenTheWaitingBound)
{
    GestureGateConfig c;
    c.rate = 1e-9;  // no refill within the test: each user has its burst
    c.burst = 3;
    c.lane = 4;
    GestureGate gate(c);
    Inbox inbox;
    GestureLane lane(gate, inbox);
    app::Refusals refusals;
    app::EntryGate<msg::GestureEvent, GestureLane> entry("GestureEvent", refusals, lane);
    for (int i = 0; i < 5; ++i) {
        entry(from("a"), Info{});  // 3 pass, 2 over the rate
    }
    EXPECT_EQ(lane.waiting(), 3u);
    EXPECT_EQ(gate.dropped_rate(), 2u);
    entry(from("b"), Info{});  // the 4th waiting
    entry(from("b"), Info{});  // a 5th would be too many
    EXPECT_EQ(lane.waiting(), 4u);
    EXPECT_EQ(gate.dropped_full(), 1u);
    EXPECT_EQ(inbox.size(), 4u);
    // The loop takes them: room again.
    for (const auto& item : inbox.drain()) {
        ASSERT_TRUE(std::holds_alternative<msg::GestureEvent>(item));
        lane.taken();
    }
    EXPECT_EQ(lane.waiting(), 0u);
    EXPECT_TRUE(entry(from("b"), Info{}));
    // A non-finite one is refused before the rate is asked, and a disposal passed over.
    msg::GestureEvent nan = from("c");
    nan.parameters({msg::Parameter()});
    nan.parameters()[0].values({std::nan("")});
    EXPECT_FALSE(entry(nan, Info{}));
    EXPECT_EQ(refusals.count("GestureEvent"), 1u);
    EXPECT_FALSE(entry(from("c"), Info{false}));
    EXPECT_EQ(gate.received(), 8u);  // 5 + 2 + 1: the refused and the disposal never reached it
}

}  // namespace
}  // namespace pbi::interpret_service
