#include "foxglove/replay.hpp"

#include "foxglove/offers.hpp"
#include "record/bus_bridge.hpp"

namespace pbi::foxglove {

namespace {
BridgeConfig replay_config(const std::string& name)
{
    BridgeConfig c;
    c.name = name;
    c.publish_topics = {};
    c.time = true;
    return c;
}
}  // namespace

ReplayBridge::ReplayBridge(const std::string& name, SceneParams scene)
    : scene_(scene), bridge_(replay_config(name), *this)
{
}

record::Status ReplayBridge::prepare(const record::Channel& channel, const record::Schema& schema)
{
    const record::BusTopic* t = record::find_bus_topic(channel.topic);
    if (t == nullptr || schema.name != t->ops->type_name || channel.message_encoding != "cdr") {
        return base::Error("channel '" + channel.topic + "' (" + schema.name + ", " + channel.message_encoding +
                           ") is not a PBI topic in CDR; not served");
    }
    topics_.insert(channel.topic);
    return {};
}

void ReplayBridge::ready() { bridge_.offer(offers_for(topics_)); }

record::Status ReplayBridge::publish(const record::Channel& channel, const record::Message& message)
{
    const record::BusTopic* t = record::find_bus_topic(channel.topic);
    if (t == nullptr) return base::Error("channel '" + channel.topic + "' was not prepared");
    bridge_.time(message.log_time);
    const std::string_view bytes(reinterpret_cast<const char*>(message.data.data()), message.data.size());
    bus::OwnedSample sample(*t->ops);
    if (!bus::decode(*t->ops, sample.data, bytes.data(), bytes.size())) {
        return base::Error("channel '" + channel.topic + "' message " + std::to_string(message.sequence) + ": not a valid " +
                           t->ops->type_name + " (" + std::to_string(bytes.size()) + " bytes)");
    }
    bridge_.deliver(channel.topic, record::key_of(*t, sample.data), bytes, message.log_time);
    for (const auto& d : derive(channel.topic, sample.data, scene_)) {
        bridge_.deliver(d.channel, d.key, d.json, message.log_time);
    }
    return {};
}

std::string ReplayBridge::state_key(const record::Channel& channel, const record::Message& message)
{
    return record::state_key_of(channel.topic, message);
}

}  // namespace pbi::foxglove
