// The bridge against a connection that keeps what it is sent and a bus side that keeps
// what it is asked: the protocol's order, subscriptions, the bus topics opened, client
// publishes and their refusals.
#include "foxglove/bridge.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pbi::foxglove {
namespace {

using json = nlohmann::json;

struct Sent {
    std::string slot, data;
    bool binary;
};

struct RecordingConnection final : web::Connection {
    explicit RecordingConnection(std::string t) : target_(std::move(t)) {}
    const std::string& id() const override { return id_; }
    const std::string& target() const override { return target_; }
    void send(const std::string& slot, web::Frame frame, bool binary) override { sent.push_back({slot, *frame, binary}); }
    std::size_t queued_bytes() const override { return 0; }
    std::size_t lost() const override { return 0; }
    // The text messages sent with this op.
    std::vector<json> ops(const std::string& op) const
    {
        std::vector<json> out;
        for (const auto& s : sent) {
            if (!s.binary && json::parse(s.data)["op"] == op) out.push_back(json::parse(s.data));
        }
        return out;
    }
    std::vector<Sent> binary() const
    {
        std::vector<Sent> out;
        for (const auto& s : sent) {
            if (s.binary) out.push_back(s);
        }
        return out;
    }
    std::string id_ = "fox-1", target_;
    std::vector<Sent> sent;
};

struct RecordingBus final : BusSide {
    void open(const std::string& t) override { calls.push_back("open " + t); }
    void close(const std::string& t) override { calls.push_back("close " + t); }
    base::Status publish(const std::string& topic, const std::string& encoding, const std::string& payload) override
    {
        if (payload == "bad") return base::Error("field 'robot_id' is missing");
        published.push_back(topic + " " + encoding + " " + payload);
        return {};
    }
    std::vector<std::string> calls, published;
};

Offer offer(const std::string& topic, bool cached = false, std::vector<std::string> sources = {})
{
    Offer o;
    o.channel = {0, topic, "cdr", "pbi::msg::X", "module pbi {};", "omgidl"};
    o.cached = cached;
    o.sources = sources.empty() ? std::vector<std::string>{topic} : std::move(sources);
    return o;
}

struct FoxgloveBridge : ::testing::Test {
    RecordingBus bus;
    std::unique_ptr<Bridge> bridge;
    void make(const std::string& token = "")
    {
        BridgeConfig c;
        c.access_token = token;
        bridge = std::make_unique<Bridge>(c, bus);
        bridge->offer({offer("pbi/robot/state"), offer("pbi/robot/map", true),
                       offer("/pbi/scene", false, {"pbi/robot/state", "pbi/robot/path"})});
    }
    std::shared_ptr<RecordingConnection> connect(const std::string& target = "/")
    {
        auto c = std::make_shared<RecordingConnection>(target);
        bridge->opened(c);
        return c;
    }
    uint32_t channel(const std::string& topic)
    {
        for (const auto& c : bridge->channels()) {
            if (c.topic == topic) return c.id;
        }
        ADD_FAILURE() << "no channel " << topic;
        return 0;
    }
    void subscribe(RecordingConnection& c, uint32_t sub, const std::string& topic)
    {
        bridge->received(c, json{{"op", "subscribe"}, {"subscriptions", {{{"id", sub}, {"channelId", channel(topic)}}}}}.dump(),
                         false);
    }
};

TEST_F(FoxgloveBridge, ANewClientGetsServerInfoThenEveryChannel)
{
    make();
    auto c = connect();
    ASSERT_GE(c->sent.size(), 2u);
    const json info = json::parse(c->sent[0].data);
    EXPECT_EQ(info["op"], "serverInfo");
    EXPECT_EQ(info["capabilities"], json::parse(R"(["clientPublish"])"));
    EXPECT_EQ(info["supportedEncodings"], json::parse(R"(["json","cdr"])"));
    const json ad = json::parse(c->sent[1].data);
    EXPECT_EQ(ad["op"], "advertise");
    ASSERT_EQ(ad["channels"].size(), 3u);
    EXPECT_EQ(ad["channels"][0]["schemaEncoding"], "omgidl");
}

TEST_F(FoxgloveBridge, ASubscriptionOpensItsSourcesAndGetsEachMessageWithItsId)
{
    make();
    auto a = connect(), b = connect();
    subscribe(*a, 7, "pbi/robot/state");
    subscribe(*b, 9, "/pbi/scene");
    EXPECT_EQ(bus.calls, (std::vector<std::string>{"open pbi/robot/state", "open pbi/robot/path"}));
    bridge->deliver("pbi/robot/state", "cye", "ABC", 42);
    bridge->deliver("pbi/robot/map", "cye", "nobody", 43);  // not subscribed: sent to no one
    ASSERT_EQ(a->binary().size(), 1u);
    EXPECT_EQ(a->binary()[0].data, message_data(7, 42, "ABC"));
    EXPECT_EQ(a->binary()[0].slot, "7\ncye");  // a slow client gets the newest per key
    EXPECT_TRUE(b->binary().empty());
    bridge->received(*a, R"({"op":"unsubscribe","subscriptionIds":[7]})", false);
    EXPECT_EQ(bus.calls.size(), 2u);  // b's scene still needs the robot state
    bridge->closed(*b);
    EXPECT_EQ(bus.calls, (std::vector<std::string>{"open pbi/robot/state", "open pbi/robot/path",
                                                    "close pbi/robot/path", "close pbi/robot/state"}));
    EXPECT_EQ(bridge->stats().messages, 1u);
}

TEST_F(FoxgloveBridge, ALateSubscriberGetsTheNewestOfEveryKeyOfACachedChannel)
{
    make();
    auto a = connect();
    subscribe(*a, 1, "pbi/robot/map");
    bridge->deliver("pbi/robot/map", "cye", "old", 1);
    bridge->deliver("pbi/robot/map", "cye", "new", 2);
    bridge->deliver("pbi/robot/map", "red", "red", 3);
    bridge->forget("pbi/robot/map", "red");
    auto late = connect();
    subscribe(*late, 5, "pbi/robot/map");
    ASSERT_EQ(late->binary().size(), 1u);
    EXPECT_EQ(late->binary()[0].data, message_data(5, 2, "new"));
}

TEST_F(FoxgloveBridge, OnlyAClientWithTheTokenMayPublishAndOnlyToTheTaskRequests)
{
    make("0123456789abcdef");
    auto stranger = connect("/");
    bridge->received(*stranger, R"({"op":"advertise","channels":[{"id":1,"topic":"pbi/task/request","encoding":"json"}]})",
                     false);
    ASSERT_EQ(stranger->ops("status").size(), 1u);
    EXPECT_EQ(stranger->ops("status")[0]["level"], 2);
    EXPECT_EQ(stranger->ops("status")[0]["message"],
              "advertise: 'pbi/task/request': publishing needs the access token (connect with ?token=...)");
    bridge->received(*stranger, std::string("\x01\x01\x00\x00\x00{}", 7), true);
    EXPECT_EQ(stranger->ops("status").back()["message"], "message data: client channel 1 was not advertised");

    auto holder = connect("/?token=0123456789abcdef");
    bridge->received(*holder, R"({"op":"advertise","channels":[{"id":1,"topic":"pbi/task/request","encoding":"json"},
        {"id":2,"topic":"pbi/primitive/command","encoding":"json"},{"id":3,"topic":"pbi/task/request","encoding":"ros1"}]})",
                     false);
    ASSERT_EQ(holder->ops("status").size(), 2u);
    EXPECT_EQ(holder->ops("status")[0]["message"],
              "advertise: clients may not publish to 'pbi/primitive/command' (only to pbi/task/request)");
    EXPECT_EQ(holder->ops("status")[1]["message"], "advertise: 'pbi/task/request': encoding 'ros1' is not json or cdr");
    bridge->received(*holder, std::string("\x01\x01\x00\x00\x00{\"a\":1}", 12), true);
    bridge->received(*holder, std::string("\x01\x01\x00\x00\x00" "bad", 8), true);
    EXPECT_EQ(bus.published, (std::vector<std::string>{"pbi/task/request json {\"a\":1}"}));
    EXPECT_EQ(holder->ops("status").back()["message"], "pbi/task/request: field 'robot_id' is missing");
    EXPECT_EQ(bridge->stats().published, 1u);
    EXPECT_EQ(bridge->stats().errors, 5u);
}

TEST_F(FoxgloveBridge, AClientMayAdvertiseSixtyFourChannelsAtMost)
{
    make();
    auto c = connect();
    json channels = json::array();
    for (int id = 0; id < 65; ++id) {
        channels.push_back({{"id", id}, {"topic", "pbi/task/request"}, {"encoding", "json"}});
    }
    bridge->received(*c, json{{"op", "advertise"}, {"channels", channels}}.dump(), false);
    ASSERT_EQ(c->ops("status").size(), 1u);
    EXPECT_EQ(c->ops("status")[0]["message"], "advertise: a client may advertise 64 channels at most; unadvertise one first");
    bridge->received(*c, R"({"op":"unadvertise","channelIds":[3]})", false);
    bridge->received(*c, R"({"op":"advertise","channels":[{"id":64,"topic":"pbi/task/request","encoding":"cdr"}]})", false);
    EXPECT_EQ(c->ops("status").size(), 1u) << "one freed, one taken";
}

TEST_F(FoxgloveBridge, AReplaysMessagesQueueInOrderWithItsTime)
{
    BridgeConfig c;
    c.time = true;
    c.publish_topics = {};
    bridge = std::make_unique<Bridge>(c, bus);
    bridge->offer({offer("pbi/robot/state")});
    auto a = connect();
    EXPECT_EQ(json::parse(a->sent[0].data)["capabilities"], json::parse(R"(["time"])"));
    subscribe(*a, 1, "pbi/robot/state");
    bridge->time(5);
    bridge->deliver("pbi/robot/state", "cye", "x", 5);
    const auto sent = a->binary();
    ASSERT_EQ(sent.size(), 2u);
    EXPECT_EQ(sent[0].data, time(5));
    EXPECT_EQ(sent[1].data, message_data(1, 5, "x"));
    EXPECT_EQ(sent[0].slot, "");  // neither takes another's place in a slow client's queue
    EXPECT_EQ(sent[1].slot, "");
}

TEST_F(FoxgloveBridge, AVanishedTopicIsUnadvertisedAndItsSubscriptionsEnd)
{
    make();
    auto a = connect();
    subscribe(*a, 1, "pbi/robot/state");
    const uint32_t id = channel("pbi/robot/state");
    bridge->offer({offer("pbi/robot/map", true), offer("/pbi/scene", false, {"pbi/robot/state"})});
    ASSERT_EQ(a->ops("unadvertise").size(), 1u);
    EXPECT_EQ(a->ops("unadvertise")[0]["channelIds"], json::array({id}));
    EXPECT_EQ(bus.calls.back(), "close pbi/robot/state");
    EXPECT_EQ(bridge->stats().subscriptions, 0u);
    bridge->offer({offer("pbi/robot/state"), offer("pbi/robot/map", true)});  // back, with its id
    EXPECT_EQ(channel("pbi/robot/state"), id);
    EXPECT_EQ(a->ops("advertise").back()["channels"][0]["id"], id);
}

TEST_F(FoxgloveBridge, MalformedMessagesGetAStatusErrorAndTheConnectionGoesOn)
{
    make();
    auto a = connect();
    for (const std::string bad : {"{", R"({"op":"fly"})", R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":999}]})"}) {
        bridge->received(*a, bad, false);
    }
    bridge->received(*a, std::string("\x01\x00", 2), true);
    subscribe(*a, 1, "pbi/robot/state");
    subscribe(*a, 1, "pbi/robot/map");  // id in use
    subscribe(*a, 2, "pbi/robot/state");  // channel subscribed already
    const auto errors = a->ops("status");
    ASSERT_EQ(errors.size(), 6u);
    EXPECT_EQ(errors[2]["message"], "subscribe: no channel 999 is advertised");
    EXPECT_EQ(errors[4]["message"], "subscribe: subscription id 1 is in use");
    bridge->deliver("pbi/robot/state", "", "x", 1);
    EXPECT_EQ(a->binary().size(), 1u);  // the good subscription works
}

}  // namespace
}  // namespace pbi::foxglove
