// The Foxglove WebSocket protocol, version 1 (subprotocol "foxglove.websocket.v1"): the
// messages a server sends, built, and the messages a client sends, parsed. Text messages
// are JSON objects with an "op"; binary ones start with a one-byte opcode, integers
// little-endian. Only what a bridge of topics needs: no parameters, services or assets.
// Pure functions, no I/O.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "base/status.hpp"

namespace pbi::foxglove {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";

// A channel the server offers.
struct Channel {
    uint32_t id = 0;
    std::string topic;
    std::string encoding;         // "cdr", "json"
    std::string schema_name;      // "pbi::msg::RobotState", "foxglove.SceneUpdate"
    std::string schema;           // the IDL text, a JSON schema
    std::string schema_encoding;  // "omgidl", "jsonschema"
};

enum class Level { kInfo = 0, kWarning = 1, kError = 2 };

// ---- server to client
std::string server_info(const std::string& name, const std::vector<std::string>& capabilities,
                        const std::vector<std::string>& supported_encodings, const std::string& session_id,
                        const std::vector<std::pair<std::string, std::string>>& metadata);
std::string status(Level level, const std::string& message);
std::string advertise(const std::vector<Channel>& channels);
std::string unadvertise(const std::vector<uint32_t>& channel_ids);
// Binary: opcode 0x01, subscription id, receive time (ns), the payload as it is.
std::string message_data(uint32_t subscription_id, uint64_t receive_ns, std::string_view payload);
// Binary: opcode 0x02, the server's time (ns).
std::string time(uint64_t ns);

// ---- client to server
struct Subscription {
    uint32_t id = 0;
    uint32_t channel_id = 0;
};
struct Subscribe {
    std::vector<Subscription> subscriptions;
};
struct Unsubscribe {
    std::vector<uint32_t> subscription_ids;
};
struct ClientChannel {
    uint32_t id = 0;
    std::string topic;
    std::string encoding;
    std::string schema_name;  // may be empty
};
struct ClientAdvertise {
    std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
    std::vector<uint32_t> channel_ids;
};
struct ClientMessage {
    uint32_t channel_id = 0;
    std::string payload;
};
using ClientOp = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise, ClientMessage>;

// A text message: subscribe, unsubscribe, advertise, unadvertise. An error names what is
// wrong in one line (not JSON at byte N, unknown op 'x', subscriptions[1].channelId: ...).
base::Expected<ClientOp> parse_text(std::string_view text);
// A binary message: opcode 0x01 (client message data). Errors name the opcode or length.
base::Expected<ClientOp> parse_binary(std::string_view data);

}  // namespace pbi::foxglove
