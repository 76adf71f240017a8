// What a Foxglove client sends to the bridge (common/foxglove Bridge::received): any text
// or binary WebSocket message. Every message is handled without a crash, what the bridge
// sends back as text is JSON, and what a client may publish only reaches the bus side
// for the allowed topic.
#include "harness.hpp"

#include <nlohmann/json.hpp>

#include "foxglove/bridge.hpp"

namespace {

struct Client final : pbi::web::Connection {
    const std::string& id() const override { return id_; }
    const std::string& target() const override { return target_; }
    void send(const std::string&, pbi::web::Frame frame, bool binary) override
    {
        if (!binary && !nlohmann::json::accept(*frame)) {
            __builtin_trap();
        }
    }
    std::size_t queued_bytes() const override { return 0; }
    std::size_t lost() const override { return 0; }
    std::string id_ = "foxglove-1", target_ = "/?token=0123456789abcdef";
};

struct Bus final : pbi::foxglove::BusSide {
    void open(const std::string&) override {}
    void close(const std::string&) override {}
    pbi::base::Status publish(const std::string& topic, const std::string&, const std::string&) override
    {
        if (topic != "pbi/task/request") {
            __builtin_trap();
        }
        return {};
    }
};

int run(const std::uint8_t* data, std::size_t size) {
    static Bus bus;
    static pbi::foxglove::Bridge bridge = [] {
        pbi::foxglove::BridgeConfig c;
        c.access_token = "0123456789abcdef";
        return pbi::foxglove::Bridge(c, bus);
    }();
    static std::shared_ptr<Client> client = [] {
        auto c = std::make_shared<Client>();
        pbi::foxglove::Offer state;
        state.channel = {0, "pbi/robot/state", "cdr", "pbi::msg::RobotState", "", "omgidl"};
        state.sources = {"pbi/robot/state"};
        pbi::foxglove::Offer map = state;
        map.channel.topic = "pbi/robot/map";
        map.cached = true;
        map.sources = {"pbi/robot/map"};
        bridge.offer({state, map});
        bridge.opened(c);
        bridge.deliver("pbi/robot/map", "cye", "map", 1);
        return c;
    }();
    if (size == 0) {
        return 0;
    }
    // The first byte chooses a text or a binary message.
    const std::string message(reinterpret_cast<const char*>(data) + 1, size - 1);
    bridge.received(*client, message, (data[0] & 1) != 0);
    bridge.deliver("pbi/robot/state", "cye", "state", 2);
    return 0;
}

std::vector<std::string> seeds() {
    using pbi::fuzz::prefixed;
    return {
        prefixed(0, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":2,"channelId":2}]})"),
        prefixed(0, R"({"op":"unsubscribe","subscriptionIds":[1]})"),
        prefixed(0, R"({"op":"advertise","channels":[{"id":7,"topic":"pbi/task/request","encoding":"json","schemaName":"pbi::msg::TaskRequest"}]})"),
        prefixed(0, R"({"op":"unadvertise","channelIds":[7]})"),
        prefixed(1, std::string("\x01\x07\x00\x00\x00{\"robot_id\":\"cye\"}", 22)),
    };
}

}  // namespace

PBI_FUZZ_TARGET(foxglove_message, run, seeds)
