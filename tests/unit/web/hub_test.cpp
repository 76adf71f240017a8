#include "web/hub.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pbi::web {
namespace {

struct Recorder : Sink {
    std::vector<std::pair<std::string, std::string>> got;
    void deliver(const std::string& slot, Frame frame) override { got.emplace_back(slot, *frame); }
};

TEST(Hub, ALateJoinerGetsHelloEveryStateThenTheEventHistory)
{
    Hub hub({.event_history = 2});
    hub.set_state("robot/state", "cye", R"({"x":1})");
    hub.set_state("robot/state", "cye", R"({"x":2})");
    hub.set_state("robot/state", "r2", R"({"x":3})");
    hub.event("speech", R"({"w":"a"})");
    hub.event("speech", R"({"w":"b"})");
    hub.event("speech", R"({"w":"c"})");
    auto r = std::make_shared<Recorder>();
    hub.attach(r, "gui-7");
    ASSERT_EQ(r->got.size(), 5u);
    EXPECT_EQ(nlohmann::json::parse(r->got[0].second), nlohmann::json::parse(R"({"ch":"hello","data":{"client":"gui-7"}})"));
    EXPECT_EQ(nlohmann::json::parse(r->got[1].second)["data"]["x"], 2);  // the newest state only
    EXPECT_EQ(r->got[1].first, Hub::slot_of("robot/state", "cye"));
    EXPECT_EQ(nlohmann::json::parse(r->got[2].second)["key"], "r2");
    EXPECT_EQ(nlohmann::json::parse(r->got[3].second)["data"]["w"], "b");  // history of 2
    EXPECT_EQ(nlohmann::json::parse(r->got[4].second)["data"]["w"], "c");
    EXPECT_TRUE(nlohmann::json::parse(r->got[4].second)["ev"].get<bool>());
    EXPECT_EQ(r->got[4].first, "");
}

TEST(Hub, UpdatesReachEveryClientAndClearedStateIsNull)
{
    Hub hub;
    auto a = std::make_shared<Recorder>(), b = std::make_shared<Recorder>();
    hub.attach(a, "a");
    hub.attach(b, "b");
    hub.set_state("intention/suggestion", "cye", R"({"id":"s1"})");
    hub.clear_state("intention/suggestion", "cye");
    hub.clear_state("intention/suggestion", "cye");  // unknown now: nothing sent
    for (const auto& r : {a, b}) {
        ASSERT_EQ(r->got.size(), 3u);
        auto j = nlohmann::json::parse(r->got[2].second);
        EXPECT_TRUE(j["data"].is_null());
        EXPECT_EQ(j["ch"], "intention/suggestion");
    }
    EXPECT_FALSE(hub.state("intention/suggestion", "cye"));
    hub.detach(a.get());
    hub.event("gui", "{}");
    EXPECT_EQ(a->got.size(), 3u);
    EXPECT_EQ(b->got.size(), 4u);
    EXPECT_EQ(hub.clients(), 1u);
}

TEST(Hub, KeysAndNamesAreEscaped)
{
    Hub hub;
    hub.set_state("program", "a \"quoted\"\nname", "1");
    EXPECT_EQ(hub.keys("program"), std::vector<std::string>{"a \"quoted\"\nname"});
    auto j = nlohmann::json::parse(Hub::state_frame("program", "a \"quoted\"\nname", "1"));
    EXPECT_EQ(j["key"], "a \"quoted\"\nname");
}

}  // namespace
}  // namespace pbi::web
