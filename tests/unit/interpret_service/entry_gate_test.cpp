// pbi-interpret's entry gate, with no bus: absurd(SpeechEvent) by hand-made events, the
// gesture lane (a user's rate, the bound on waiting gesture events) through app::EntryGate,
// and the stop lane (a stop goes ahead of a backlog).
#include "interpret_service/entry_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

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
    EXPECT_EQ(inbox.size(kOrdinaryLane), 4u);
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

// The stops of deploy/semantics.xml are its two Stop rules' inputs; a spoken stop and a
// two-fist stop that arrive behind a backlog of gesture events leave the inbox first, and
// a rejected "stop" or another command keeps its place.
TEST(InterpretEntryGate, StopsGoAheadOfTheBacklog)
{
    const StopInputs stops =
        StopInputs::of(interpretation::Semantics::load(std::string(PBI_SOURCE_DIR) + "/deploy/semantics.xml"));
    EXPECT_EQ(stops.parses, (std::set<std::string>{"stop"}));
    EXPECT_EQ(stops.gestures, (std::set<std::string>{"GP2"}));

    GestureGateConfig c;
    c.burst = 100;
    GestureGate gate(c);
    Inbox inbox;
    GestureLane lane(gate, inbox, stops);
    app::Refusals refusals;
    app::EntryGate<msg::GestureEvent, GestureLane> gestures("GestureEvent", refusals, lane);
    auto speech = app::EntryGate<msg::SpeechEvent, Inbox>("SpeechEvent", refusals, inbox, kOrdinaryLane)
                      .lane_by([&](const msg::SpeechEvent& e) { return stops.stops(e) ? kStopLane : kOrdinaryLane; });
    auto said = [](const std::string& parse, bool accepted) {
        msg::SpeechEvent e = utterance(kT, kT + 1, {});
        e.parse(parse);
        e.accepted(accepted);
        return e;
    };
    for (int i = 0; i < 5; ++i) gestures(from("a"), Info{});
    speech(said("goto_deictic", true), Info{});
    speech(said("stop", false), Info{});
    msg::GestureEvent fists = from("a");
    fists.symbol("GP2");
    gestures(fists, Info{});
    speech(said("stop", true), Info{});
    std::vector<std::string> order;
    for (const auto& item : inbox.drain()) {
        if (const auto* g = std::get_if<msg::GestureEvent>(&item)) order.push_back(g->symbol());
        if (const auto* e = std::get_if<msg::SpeechEvent>(&item)) order.push_back(e->parse() + (e->accepted() ? "" : "?"));
    }
    EXPECT_EQ(order, (std::vector<std::string>{"GP2", "stop", "PTI", "PTI", "PTI", "PTI", "PTI", "goto_deictic", "stop?"}));
}

}  // namespace
}  // namespace pbi::interpret_service
