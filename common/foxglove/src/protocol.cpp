#include "foxglove/protocol.hpp"

#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

namespace pbi::foxglove {

namespace {

using json = nlohmann::json;

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

void put_le(std::string& out, uint64_t v, int bytes)
{
    for (int i = 0; i < bytes; ++i) {
        out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    }
}

uint64_t get_le(std::string_view in, std::size_t at, int bytes)
{
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) {
        v |= static_cast<uint64_t>(static_cast<unsigned char>(in[at + i])) << (8 * i);
    }
    return v;
}

// Reads the array `key` of `j`, handing each element and its path ("channels[2]") to f;
// the first error wins.
template <class F>
base::Status each(const json& j, const char* key, F&& f)
{
    if (!j.contains(key) || !j[key].is_array()) {
        return base::Error(std::string("'") + key + "' must be an array");
    }
    for (std::size_t i = 0; i < j[key].size(); ++i) {
        if (auto st = f(j[key][i], std::string(key) + "[" + std::to_string(i) + "]"); !st) {
            return st;
        }
    }
    return {};
}

base::Expected<uint32_t> id_of(const json& j, const std::string& path)
{
    if (!j.is_number_unsigned() || j.get<uint64_t>() > std::numeric_limits<uint32_t>::max()) {
        return base::Error(path + " must be an unsigned 32-bit integer, not " + dump(j).substr(0, 40));
    }
    return j.get<uint32_t>();
}

base::Expected<uint32_t> field_id(const json& element, const char* field, const std::string& path)
{
    if (!element.is_object() || !element.contains(field)) {
        return base::Error(path + "." + field + " is missing");
    }
    return id_of(element[field], path + "." + field);
}

base::Expected<std::string> field_string(const json& element, const char* field, const std::string& path, bool required)
{
    if (!element.contains(field)) {
        if (required) return base::Error(path + "." + field + " is missing");
        return std::string();
    }
    if (!element[field].is_string()) {
        return base::Error(path + "." + field + " must be a string, not " + dump(element[field]).substr(0, 40));
    }
    return element[field].get<std::string>();
}

base::Expected<std::vector<uint32_t>> ids(const json& j, const char* key)
{
    std::vector<uint32_t> out;
    auto st = each(j, key, [&](const json& e, const std::string& path) -> base::Status {
        auto id = id_of(e, path);
        if (!id) return id.error();
        out.push_back(*id);
        return {};
    });
    if (!st) return st.error();
    return out;
}

}  // namespace

std::string server_info(const std::string& name, const std::vector<std::string>& capabilities,
                        const std::vector<std::string>& supported_encodings, const std::string& session_id,
                        const std::vector<std::pair<std::string, std::string>>& metadata)
{
    json m = json::object();
    for (const auto& [k, v] : metadata) m[k] = v;
    return dump({{"op", "serverInfo"},
                 {"name", name},
                 {"capabilities", capabilities},
                 {"supportedEncodings", supported_encodings},
                 {"metadata", m},
                 {"sessionId", session_id}});
}

std::string status(Level level, const std::string& message)
{
    return dump({{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
}

std::string advertise(const std::vector<Channel>& channels)
{
    json list = json::array();
    for (const auto& c : channels) {
        list.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"encoding", c.encoding},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema},
                        {"schemaEncoding", c.schema_encoding}});
    }
    return dump({{"op", "advertise"}, {"channels", list}});
}

std::string unadvertise(const std::vector<uint32_t>& channel_ids)
{
    return dump({{"op", "unadvertise"}, {"channelIds", channel_ids}});
}

std::string message_data(uint32_t subscription_id, uint64_t receive_ns, std::string_view payload)
{
    std::string out;
    out.reserve(13 + payload.size());
    out.push_back('\x01');
    put_le(out, subscription_id, 4);
    put_le(out, receive_ns, 8);
    out.append(payload);
    return out;
}

std::string time(uint64_t ns)
{
    std::string out(1, '\x02');
    put_le(out, ns, 8);
    return out;
}

base::Expected<ClientOp> parse_text(std::string_view text)
{
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        return base::Error("not JSON at byte " + std::to_string(e.byte) + ": " + std::string(text.substr(0, 40)));
    } catch (const json::exception& e) {  // e.g. a number beyond a double
        return base::Error(std::string("not JSON: ") + e.what() + ": " + std::string(text.substr(0, 40)));
    }
    if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) {
        return base::Error("a text message must be a JSON object with a string 'op': " + std::string(text.substr(0, 40)));
    }
    const std::string op = j["op"];
    if (op == "subscribe") {
        Subscribe s;
        auto st = each(j, "subscriptions", [&](const json& e, const std::string& path) -> base::Status {
            auto id = field_id(e, "id", path);
            if (!id) return id.error();
            auto channel = field_id(e, "channelId", path);
            if (!channel) return channel.error();
            s.subscriptions.push_back({*id, *channel});
            return {};
        });
        if (!st) return base::Error("subscribe: " + st.error().message());
        return ClientOp{s};
    }
    if (op == "unsubscribe") {
        auto list = ids(j, "subscriptionIds");
        if (!list) return base::Error("unsubscribe: " + list.error().message());
        return ClientOp{Unsubscribe{*list}};
    }
    if (op == "advertise") {
        ClientAdvertise a;
        auto st = each(j, "channels", [&](const json& e, const std::string& path) -> base::Status {
            ClientChannel c;
            auto id = field_id(e, "id", path);
            if (!id) return id.error();
            c.id = *id;
            auto topic = field_string(e, "topic", path, true);
            if (!topic) return topic.error();
            auto encoding = field_string(e, "encoding", path, true);
            if (!encoding) return encoding.error();
            auto schema = field_string(e, "schemaName", path, false);
            if (!schema) return schema.error();
            c.topic = *topic, c.encoding = *encoding, c.schema_name = *schema;
            a.channels.push_back(std::move(c));
            return {};
        });
        if (!st) return base::Error("advertise: " + st.error().message());
        return ClientOp{a};
    }
    if (op == "unadvertise") {
        auto list = ids(j, "channelIds");
        if (!list) return base::Error("unadvertise: " + list.error().message());
        return ClientOp{ClientUnadvertise{*list}};
    }
    return base::Error("unknown op '" + op.substr(0, 40) + "' (this server knows subscribe, unsubscribe, advertise, unadvertise)");
}

base::Expected<ClientOp> parse_binary(std::string_view data)
{
    if (data.empty()) {
        return base::Error("an empty binary message");
    }
    const auto opcode = static_cast<unsigned char>(data[0]);
    if (opcode != 0x01) {
        return base::Error("unknown binary opcode " + std::to_string(opcode) + " (this server knows 1, client message data)");
    }
    if (data.size() < 5) {
        return base::Error("client message data of " + std::to_string(data.size()) +
                           " bytes: the opcode and channel id need 5");
    }
    return ClientOp{ClientMessage{static_cast<uint32_t>(get_le(data, 1, 4)), std::string(data.substr(5))}};
}

}  // namespace pbi::foxglove
