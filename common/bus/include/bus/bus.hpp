// Typed publish/subscribe over the DDS vendor chosen at configure time (PBI_DDS).
// Nothing in this header names a vendor; common/bus/src/<vendor>_backend.cpp does.
//
//   bus::Participant bus(bus::BusConfig::from_env("pbi-robot"));
//   auto state = bus.publisher(bus::topics::kRobotState);
//   auto cmds = bus.subscriber(bus::topics::kPrimitiveCommand,
//                              [&](const msg::PrimitiveCommand& c, const bus::SampleInfo&) {...});
//
// Threading: callbacks run on a middleware thread, one at a time per subscriber; keep
// them short (hand the sample to your own queue). Publisher::write is thread-safe.
// Lifetime: publishers and subscribers keep their participant's middleware alive, so
// they may be destroyed in any order; destroying a Subscriber waits for its callback.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <type_traits>
#include <string>
#include <vector>

#include "base/status.hpp"
#include "bus/config.hpp"
#include "bus/topics.hpp"
#include "bus/type_support.hpp"

namespace pbi::bus {

using Clock = std::chrono::steady_clock;
using Timeout = std::chrono::nanoseconds;

struct SampleInfo {
    int64_t source_timestamp_ns = 0;  // when the writer wrote it
    bool valid_data = true;           // false: the instance was disposed (the sample is default)
    std::string writer;               // GUID of the writer
};

struct EndpointInfo {
    enum class Kind { kPublisher, kSubscriber };
    Kind kind;
    std::string topic;
    std::string type_name;
    std::string participant;  // participant name, "<program>@<host>:<pid>"
    std::string guid;  // 32 lower-case hex digits, as pbi/bus/matches names it (bus/matches.hpp)
    std::string partition;
    std::string participant_user_data;  // its participant's USER_DATA, as bytes
};

// A failure in the steady state: the middleware refused a write.
using Status = base::Status;

namespace detail {
class Core;
class Writer {
public:
    virtual ~Writer() = default;
    virtual Status write(const void* sample) = 0;
    virtual Status dispose(const void* sample) = 0;
    virtual std::size_t matched() const = 0;
    virtual bool wait_for_matched(std::size_t count, Timeout timeout) const = 0;
    virtual bool wait_for_acknowledgments(Timeout timeout) = 0;
    virtual std::string guid() const = 0;  // 32 lower-case hex digits
};
// Called with a sample of the reader's type (owned by the reader, valid during the call).
using SampleHandler = std::function<void(const void* sample, const SampleInfo& info)>;
class Reader {
public:
    virtual ~Reader() = default;
    // Pull mode (no handler): take the oldest sample the middleware still holds.
    virtual bool take(void* sample, SampleInfo& info) = 0;
    virtual bool wait_for_data(Timeout timeout) = 0;
    virtual std::size_t matched() const = 0;
    virtual bool wait_for_matched(std::size_t count, Timeout timeout) const = 0;
    virtual std::string guid() const = 0;
};
std::unique_ptr<Writer> make_writer(const std::shared_ptr<Core>& core, const char* topic, Intent intent,
                                    const TypeOps& ops);
std::unique_ptr<Reader> make_reader(const std::shared_ptr<Core>& core, const char* topic, Intent intent,
                                    const TypeOps& ops, SampleHandler handler);
}  // namespace detail

template <class T>
class Publisher {
public:
    explicit Publisher(std::unique_ptr<detail::Writer> w) : writer_(std::move(w)) {}
    Status write(const T& sample) { return writer_->write(&sample); }
    // Removes the sample's instance (its key) from every reader, e.g. a deleted program.
    Status dispose(const T& sample) { return writer_->dispose(&sample); }
    // Readers matched as this side sees it (the other side may not have matched yet).
    std::size_t matched() const { return writer_->matched(); }
    // True once at least `count` readers are matched on both sides: each has announced that
    // it matched this writer (pbi/bus/matches), so what is written now reaches it, volatile
    // or not. False at the timeout. ROS 2 profiles (kRos2*) count this side's matches only.
    bool wait_for_matched(std::size_t count, Timeout timeout) const { return writer_->wait_for_matched(count, timeout); }
    // Reliable topics: true once every matched reader has acknowledged every sample.
    bool wait_for_acknowledgments(Timeout timeout) { return writer_->wait_for_acknowledgments(timeout); }
    // This writer's GUID, as EndpointInfo::guid names it.
    std::string guid() const { return writer_->guid(); }

private:
    std::unique_ptr<detail::Writer> writer_;
};

template <class T>
using Callback = std::function<void(const T& sample, const SampleInfo& info)>;

// Either push mode (a callback per sample) or pull mode (take / wait_for_sample), chosen
// at creation. In pull mode the middleware's history is the queue, so the topic's QoS
// decides what a slow reader keeps (a sensor stream keeps only the newest).
template <class T>
class Subscriber {
public:
    explicit Subscriber(std::unique_ptr<detail::Reader> r) : reader_(std::move(r)) {}

    // The oldest sample held, if any (disposals are skipped: use push mode to see them).
    std::optional<T> take()
    {
        T sample;
        SampleInfo info;
        while (reader_->take(&sample, info)) {
            if (info.valid_data) {
                return sample;
            }
        }
        return std::nullopt;
    }
    // The next sample, waiting for it until the timeout.
    std::optional<T> wait_for_sample(Timeout timeout)
    {
        const auto deadline = Clock::now() + timeout;
        for (;;) {
            if (auto s = take()) {
                return s;
            }
            const auto left = deadline - Clock::now();
            if (left <= Timeout::zero() || !reader_->wait_for_data(left)) {
                return take();
            }
        }
    }
    std::vector<T> take_all()
    {
        std::vector<T> all;
        while (auto s = take()) {
            all.push_back(std::move(*s));
        }
        return all;
    }
    // Writers matched as this side sees it.
    std::size_t matched() const { return reader_->matched(); }
    // True once at least `count` writers are matched on both sides (as for a Publisher):
    // what they write from now on is sent to this reader.
    bool wait_for_matched(std::size_t count, Timeout timeout) const { return reader_->wait_for_matched(count, timeout); }
    // This reader's GUID, as EndpointInfo::guid names it.
    std::string guid() const { return reader_->guid(); }

private:
    std::unique_ptr<detail::Reader> reader_;
};

class Participant {
public:
    // Joins the domain and partition of `config`. Throws ConfigError when the middleware
    // refuses (bad domain id, unreadable vendor profile).
    explicit Participant(const BusConfig& config);
    ~Participant();
    Participant(const Participant&) = delete;
    Participant& operator=(const Participant&) = delete;

    template <class T>
    Publisher<T> publisher(const Topic<T>& topic)
    {
        return Publisher<T>(detail::make_writer(core_, topic.name, topic.intent, type_ops<T>()));
    }
    // Push mode: `callback` is called for every sample.
    template <class T>
    Subscriber<T> subscriber(const Topic<T>& topic, std::type_identity_t<Callback<T>> callback)
    {
        auto handler = [cb = std::move(callback)](const void* s, const SampleInfo& i) {
            cb(*static_cast<const T*>(s), i);
        };
        return Subscriber<T>(detail::make_reader(core_, topic.name, topic.intent, type_ops<T>(), handler));
    }
    // Pull mode: take samples with Subscriber::take / wait_for_sample.
    template <class T>
    Subscriber<T> subscriber(const Topic<T>& topic)
    {
        return Subscriber<T>(detail::make_reader(core_, topic.name, topic.intent, type_ops<T>(), {}));
    }
    // Type-erased forms for tools that handle every topic alike (`pbi topic`).
    std::unique_ptr<detail::Writer> writer(const char* topic, Intent intent, const TypeOps& ops);
    std::unique_ptr<detail::Reader> reader(const char* topic, Intent intent, const TypeOps& ops,
                                           detail::SampleHandler handler);

    // Every reader and writer discovered so far in this domain, this participant's
    // included, in any partition.
    std::vector<EndpointInfo> endpoints() const;
    // Waits until pred(endpoints()) holds; false at the timeout.
    bool wait_for_endpoints(const std::function<bool(const std::vector<EndpointInfo>&)>& pred,
                            Timeout timeout) const;

    const BusConfig& config() const { return config_; }
    // This participant's GUID (prefix and entity id 000001c1), 32 lower-case hex digits.
    std::string guid() const;
    // The vendor this build uses, "fastdds" or "cyclonedds".
    static const char* vendor();

private:
    BusConfig config_;
    std::shared_ptr<detail::Core> core_;
};

}  // namespace pbi::bus
