// A recording served to Foxglove clients without a bus: a record::ReplaySink that offers
// the recording's channels (foxglove/offers.hpp) on its own Bridge, and hands each
// replayed message to it, with the derived channels it feeds, and the replay's clock as
// the server's time (the `time` capability: Foxglove follows the recording's time).
// Message times are the messages' log times, the time source the time messages use.
// Clients may not publish to a replay.
#pragma once

#include <set>
#include <string>

#include "foxglove/bridge.hpp"
#include "foxglove/scene.hpp"
#include "record/replayer.hpp"

namespace pbi::foxglove {

class ReplayBridge final : public record::ReplaySink, private BusSide {
public:
    explicit ReplayBridge(const std::string& name = "pbi replay", SceneParams scene = {});

    // The endpoint for a web::Server (foxglove::kSubprotocol).
    Bridge& bridge() { return bridge_; }

    // Refuses channels that are not PBI topics in CDR, as the bus replay does.
    record::Status prepare(const record::Channel& channel, const record::Schema& schema) override;
    record::Status publish(const record::Channel& channel, const record::Message& message) override;
    // Offers the prepared channels.
    void ready() override;
    std::string state_key(const record::Channel& channel, const record::Message& message) override;

private:
    void open(const std::string&) override {}
    void close(const std::string&) override {}
    base::Status publish(const std::string&, const std::string&, const std::string&) override
    {
        return base::Error("a replay takes no messages from clients");
    }

    const SceneParams scene_;
    Bridge bridge_;
    std::set<std::string> topics_;
};

}  // namespace pbi::foxglove
