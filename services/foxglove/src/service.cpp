#include "foxglove_service/service.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <map>
#include <set>
#include <system_error>

#include <pbi_idl/json_support.hpp>
#include <pbi_idl/pbi_finite.hpp>
#include <pbi_idl/pbi_reflect.hpp>
#include <spdlog/spdlog.h>

#include "app/service_loop.hpp"
#include "foxglove/offers.hpp"
#include "foxglove/scene.hpp"
#include "record/bus_bridge.hpp"

namespace pbi::foxglove_service {

namespace {

uint64_t wall_ns()
{
    return static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

std::string host_name()
{
    char buf[256] = {};
    return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string("localhost");
}

}  // namespace

// The bus side of the bridge: a reader per open topic, whose samples go to the bridge
// as their CDR bytes and as the derived channels they feed; the writer of client requests.
class FoxgloveService::Tap final : public foxglove::BusSide {
public:
    Tap(bus::Participant& participant, const foxglove::SceneParams& scene)
        : participant_(participant), scene_(scene), requests_(participant.publisher(bus::topics::kTaskRequest))
    {
    }
    void attach(foxglove::Bridge& bridge) { bridge_ = &bridge; }

    void open(const std::string& topic) override
    {
        const record::BusTopic* t = record::find_bus_topic(topic);
        if (t == nullptr) return;
        readers_[topic] = participant_.reader(t->name.c_str(), t->intent, *t->ops,
                                              [this, t](const void* sample, const bus::SampleInfo& info) {
                                                  if (info.valid_data) {
                                                      on_sample(*t, sample);
                                                  } else if (t->ops->has_key) {  // a deleted program
                                                      bridge_->forget(t->name, record::key_of(*t, sample));
                                                  }
                                              });
    }
    void close(const std::string& topic) override { readers_.erase(topic); }

    base::Status publish(const std::string& topic, const std::string& encoding, const std::string& payload) override
    {
        if (topic != bus::topics::kTaskRequest.name) {
            return base::Error("not a topic clients may publish to");
        }
        msg::TaskRequest r;
        if (encoding == "json") {
            try {
                msg::from_json(nlohmann::ordered_json::parse(payload), r, "");
            } catch (const nlohmann::ordered_json::parse_error& e) {
                return base::Error("not JSON at byte " + std::to_string(e.byte) + ": " + payload.substr(0, 40));
            } catch (const nlohmann::ordered_json::exception& e) {  // e.g. a number beyond a double
                return base::Error(std::string("not JSON: ") + e.what());
            } catch (const json_support::FieldError& e) {
                return base::Error(std::string(e.what()));
            }
        } else if (!bus::decode(bus::type_ops<msg::TaskRequest>(), &r, payload.data(), payload.size())) {
            return base::Error("not a valid CDR pbi::msg::TaskRequest (" + std::to_string(payload.size()) + " bytes)");
        }
        if (r.robot_id().empty()) return base::Error("field 'robot_id' is empty: name the robot");
        // The arbiter refuses it too, but a NaN should not travel that far from the bridge.
        if (auto path = msg::first_non_finite(r)) return base::Error("field '" + *path + "' is not a finite number");
        if (r.request_id().empty()) r.request_id("foxglove-" + std::to_string(++published_));
        if (r.source().empty()) r.source("foxglove");
        if (r.stamp() == 0) r.stamp(static_cast<int64_t>(wall_ns()));
        return requests_.write(r);
    }

private:
    void on_sample(const record::BusTopic& t, const void* sample)
    {
        const uint64_t now = wall_ns();
        std::string bytes(bus::encoded_size(*t.ops, sample), '\0');
        bytes.resize(bus::encode(*t.ops, sample, bytes.data(), bytes.size()));
        bridge_->deliver(t.name, record::key_of(t, sample), bytes, now);
        for (const auto& d : foxglove::derive(t.name, sample, scene_)) {
            bridge_->deliver(d.channel, d.key, d.json, now);
        }
    }

    bus::Participant& participant_;
    const foxglove::SceneParams scene_;
    bus::Publisher<msg::TaskRequest> requests_;
    foxglove::Bridge* bridge_ = nullptr;
    std::map<std::string, std::unique_ptr<bus::detail::Reader>> readers_;  // Bridge calls one at a time
    std::atomic<uint64_t> published_{0};
};

FoxgloveService::FoxgloveService(const FoxgloveConfig& config, bus::Participant& participant)
    : config_(config), participant_(participant), tap_(std::make_unique<Tap>(participant, config.scene))
{
    foxglove::BridgeConfig b;
    b.access_token = config.access_token;
    b.metadata = {{"vendor", bus::Participant::vendor()},
                  {"partition", participant.config().partition},
                  {"host", host_name()}};
    bridge_ = std::make_unique<foxglove::Bridge>(b, *tap_);
    tap_->attach(*bridge_);
    try {
        server_ = std::make_unique<web::Server>(config_.server, *bridge_, web::Assets{});
    } catch (const std::system_error& e) {
        throw app::ConfigError(e.what());
    }
}

FoxgloveService::~FoxgloveService()
{
    server_.reset();  // no client calls into the bridge after this
    bridge_.reset();  // closes the readers, whose callbacks use the bridge
}

std::vector<foxglove::Offer> FoxgloveService::offers() const
{
    // Topics some other participant publishes in this partition.
    const std::string self = participant_.guid().substr(0, 24);
    std::set<std::string> published;
    for (const auto& e : participant_.endpoints()) {
        if (e.kind == bus::EndpointInfo::Kind::kPublisher && e.partition == participant_.config().partition &&
            e.guid.substr(0, 24) != self) {
            published.insert(e.topic);
        }
    }
    return foxglove::offers_for(published);
}

int FoxgloveService::run(app::ShutdownSignal& stop)
{
    server_->start();
    const std::string& address = config_.server.address;
    const std::string shown = address == "0.0.0.0" || address == "::" ? "localhost" : address;
    std::cout << "pbi-foxglove: connect Foxglove to ws://" << shown << ":" << server_->port() << "/" << std::endl;
    spdlog::info("active url=ws://{}:{}/ address={} partition={} publish={}", shown, server_->port(), address,
                 participant_.config().partition, config_.access_token.empty() ? "anyone" : "token");
    const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(config_.discovery_period));
    std::set<std::string> shown_topics;
    app::ServiceLoop loop(stop);
    const int sig = loop.run([&] {
        const auto now = offers();
        std::set<std::string> topics;
        for (const auto& o : now) topics.insert(o.channel.topic);
        if (topics != shown_topics) {
            bridge_->offer(now);
            spdlog::info("channels={}", topics.size());
            shown_topics = std::move(topics);
        }
        return period;
    });
    const auto s = bridge_->stats();
    spdlog::info("stopping signal={} clients={} messages={} lost={} errors={} published={} refused_clients={}", sig, s.clients,
                 s.messages, s.lost, s.errors, s.published, server_->refused_clients());
    server_->stop();
    return 0;
}

}  // namespace pbi::foxglove_service
