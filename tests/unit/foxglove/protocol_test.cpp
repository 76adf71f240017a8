// The messages of foxglove.websocket.v1 against the layouts and examples of its
// specification (docs/spec.md of the protocol's repository).
#include "foxglove/protocol.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pbi::foxglove {
namespace {

using json = nlohmann::json;

TEST(FoxgloveProtocol, MessageDataIsOpcodeSubscriptionTimeAndPayloadLittleEndian)
{
    const std::string m = message_data(0x04030201u, 0x0807060504030201ull, std::string("\x00\x01xy", 4));
    const std::string expected("\x01\x01\x02\x03\x04\x01\x02\x03\x04\x05\x06\x07\x08\x00\x01xy", 17);
    EXPECT_EQ(m, expected);
    EXPECT_EQ(time(1), std::string("\x02\x01\x00\x00\x00\x00\x00\x00\x00", 9));
}

TEST(FoxgloveProtocol, ServerMessagesHaveTheSpecifiedFields)
{
    const json info = json::parse(server_info("pbi", {"clientPublish", "time"}, {"json"}, "17", {{"k", "v"}}));
    EXPECT_EQ(info, json::parse(R"({"op":"serverInfo","name":"pbi","capabilities":["clientPublish","time"],
        "supportedEncodings":["json"],"metadata":{"k":"v"},"sessionId":"17"})"));
    EXPECT_EQ(json::parse(status(Level::kWarning, "w")), json::parse(R"({"op":"status","level":1,"message":"w"})"));
    const json ad = json::parse(advertise({{3, "pbi/robot/state", "cdr", "pbi::msg::RobotState", "module pbi {};", "omgidl"}}));
    EXPECT_EQ(ad, json::parse(R"({"op":"advertise","channels":[{"id":3,"topic":"pbi/robot/state","encoding":"cdr",
        "schemaName":"pbi::msg::RobotState","schema":"module pbi {};","schemaEncoding":"omgidl"}]})"));
    EXPECT_EQ(json::parse(unadvertise({1, 2})), json::parse(R"({"op":"unadvertise","channelIds":[1,2]})"));
}

TEST(FoxgloveProtocol, TheSpecificationsClientExamplesParse)
{
    auto s = parse_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
    ASSERT_TRUE(s) << s.error().message();
    const auto& subs = std::get<Subscribe>(*s).subscriptions;
    ASSERT_EQ(subs.size(), 2u);
    EXPECT_EQ(subs[1].id, 1u);
    EXPECT_EQ(subs[1].channel_id, 5u);
    auto u = parse_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})");
    ASSERT_TRUE(u);
    EXPECT_EQ(std::get<Unsubscribe>(*u).subscription_ids, (std::vector<uint32_t>{0, 1}));
    auto a = parse_text(R"({"op":"advertise","channels":[{"id":1,"topic":"foo","encoding":"protobuf","schemaName":"ExampleMsg"}]})");
    ASSERT_TRUE(a);
    const auto& c = std::get<ClientAdvertise>(*a).channels.at(0);
    EXPECT_EQ(c.topic, "foo");
    EXPECT_EQ(c.encoding, "protobuf");
    EXPECT_EQ(c.schema_name, "ExampleMsg");
    auto ua = parse_text(R"({"op":"unadvertise","channelIds":[1,2]})");
    ASSERT_TRUE(ua);
    EXPECT_EQ(std::get<ClientUnadvertise>(*ua).channel_ids, (std::vector<uint32_t>{1, 2}));
    auto m = parse_binary(std::string("\x01\x07\x00\x00\x00{}", 7));
    ASSERT_TRUE(m);
    EXPECT_EQ(std::get<ClientMessage>(*m).channel_id, 7u);
    EXPECT_EQ(std::get<ClientMessage>(*m).payload, "{}");
}

TEST(FoxgloveProtocol, MalformedClientMessagesNameWhatIsWrong)
{
    auto error_of = [](const base::Expected<ClientOp>& r) { return r ? std::string("parsed") : r.error().message(); };
    EXPECT_EQ(error_of(parse_text("{oops")), "not JSON at byte 2: {oops");
    EXPECT_EQ(error_of(parse_text(R"([1])")), "a text message must be a JSON object with a string 'op': [1]");
    EXPECT_TRUE(error_of(parse_text("4e544")).starts_with("not JSON: ")) << error_of(parse_text("4e544"));
    EXPECT_EQ(error_of(parse_text(R"({"op":"getParameters"})")),
              "unknown op 'getParameters' (this server knows subscribe, unsubscribe, advertise, unadvertise)");
    EXPECT_EQ(error_of(parse_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1},{"id":-1,"channelId":1}]})")),
              "subscribe: subscriptions[1].id must be an unsigned 32-bit integer, not -1");
    EXPECT_EQ(error_of(parse_text(R"({"op":"subscribe","subscriptions":[{"id":0}]})")),
              "subscribe: subscriptions[0].channelId is missing");
    EXPECT_EQ(error_of(parse_text(R"({"op":"unsubscribe"})")), "unsubscribe: 'subscriptionIds' must be an array");
    EXPECT_EQ(error_of(parse_text(R"({"op":"advertise","channels":[{"id":1,"topic":7,"encoding":"json"}]})")),
              "advertise: channels[0].topic must be a string, not 7");
    EXPECT_EQ(error_of(parse_text(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})")),
              "subscribe: subscriptions[0].id must be an unsigned 32-bit integer, not 4294967296");
    EXPECT_EQ(error_of(parse_binary("")), "an empty binary message");
    EXPECT_EQ(error_of(parse_binary(std::string("\x02\x00", 2))),
              "unknown binary opcode 2 (this server knows 1, client message data)");
    EXPECT_EQ(error_of(parse_binary(std::string("\x01\x00\x00", 3))),
              "client message data of 3 bytes: the opcode and channel id need 5");
}

}  // namespace
}  // namespace pbi::foxglove
