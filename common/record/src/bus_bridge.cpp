#include "record/bus_bridge.hpp"

#include <chrono>
#include <thread>

#include <pbi_idl/pbi_reflect.hpp>

namespace pbi::record {

namespace {

uint64_t wall_ns()
{
    return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count());
}

}  // namespace

const std::vector<BusTopic>& bus_topics()
{
    static const std::vector<BusTopic> all = [] {
        std::vector<BusTopic> t;
        bus::for_each_topic([&]<class T>(const bus::Topic<T>& topic) {
            t.push_back(BusTopic{topic.name, topic.intent, &bus::type_ops<T>(),
                                 [](void* sample, const std::function<int64_t(int64_t)>& f) {
                                     msg::map_times(*static_cast<T*>(sample), f);
                                 }});
        });
        return t;
    }();
    return all;
}

const BusTopic* find_bus_topic(const std::string& name)
{
    for (const auto& t : bus_topics()) {
        if (t.name == name) {
            return &t;
        }
    }
    return nullptr;
}

BusRecorder::BusRecorder(bus::Participant& participant, Recorder& recorder, const std::vector<const BusTopic*>& topics)
{
    for (const BusTopic* t : topics) {
        const std::size_t index =
            recorder.add_topic(RecordedTopic{t->name, t->ops->type_name, std::string(bus::to_string(t->intent))});
        const bus::TypeOps* ops = t->ops;
        readers_.push_back(participant.reader(
            t->name.c_str(), t->intent, *ops, [&recorder, index, ops](const void* sample, const bus::SampleInfo& info) {
                if (!info.valid_data) {
                    return;  // a disposal carries no sample to record
                }
                std::vector<std::byte> bytes(bus::encoded_size(*ops, sample));
                const std::size_t n = bus::encode(*ops, sample, reinterpret_cast<char*>(bytes.data()), bytes.size());
                bytes.resize(n);
                const uint64_t publish = info.source_timestamp_ns > 0 ? static_cast<uint64_t>(info.source_timestamp_ns)
                                                                      : wall_ns();
                recorder.push(index, wall_ns(), publish, std::move(bytes));
            }));
    }
}

BusRecorder::~BusRecorder() = default;

struct BusReplaySink::Out {
    const BusTopic* topic;
    std::unique_ptr<bus::detail::Writer> writer;
    std::unique_ptr<bus::OwnedSample> sample;
};

BusReplaySink::BusReplaySink(bus::Participant& participant, bus::Timeout match_wait)
    : participant_(participant), match_wait_(match_wait)
{
}

BusReplaySink::~BusReplaySink() = default;

Status BusReplaySink::prepare(const Channel& channel, const Schema& schema)
{
    const BusTopic* t = find_bus_topic(channel.topic);
    if (t == nullptr) {
        return base::Error("channel " + std::to_string(channel.id) + " '" + channel.topic +
                           "' is not a PBI topic; not replayed");
    }
    if (schema.name != t->ops->type_name) {
        return base::Error("channel '" + channel.topic + "' has schema '" + schema.name + "', expected '" +
                           t->ops->type_name + "'; not replayed");
    }
    if (channel.message_encoding != "cdr") {
        return base::Error("channel '" + channel.topic + "' has message encoding '" + channel.message_encoding +
                           "', expected 'cdr'; not replayed");
    }
    auto out = std::make_unique<Out>();
    out->topic = t;
    out->writer = participant_.writer(t->name.c_str(), t->intent, *t->ops);
    out->sample = std::make_unique<bus::OwnedSample>(*t->ops);
    out_[channel.id] = std::move(out);
    return {};
}

Status BusReplaySink::publish(const Channel& channel, const Message& message)
{
    const auto it = out_.find(channel.id);
    if (it == out_.end()) {
        return base::Error("channel " + std::to_string(channel.id) + " was not prepared");
    }
    Out& o = *it->second;
    ready();
    if (!bus::decode(*o.topic->ops, o.sample->data, reinterpret_cast<const char*>(message.data.data()),
                     message.data.size())) {
        return base::Error("channel '" + channel.topic + "' message " + std::to_string(message.sequence) +
                           " at log time " + std::to_string(message.log_time) + ": not a valid " +
                           o.topic->ops->type_name + " (" + std::to_string(message.data.size()) + " bytes)");
    }
    if (restamp_rate_) {
        const auto log = static_cast<int64_t>(message.log_time);
        if (first_wall_ns_ == 0) {
            first_log_ns_ = log;
            first_wall_ns_ = static_cast<int64_t>(wall_ns());
        }
        const double rate = *restamp_rate_ > 0 ? *restamp_rate_ : 1.0;
        const int64_t log0 = first_log_ns_, wall0 = first_wall_ns_;
        o.topic->map_times(o.sample->data, [=](int64_t t) {
            return t == 0 ? 0 : wall0 + static_cast<int64_t>(static_cast<double>(t - log0) / rate);
        });
    }
    bus::Status st = o.writer->write(o.sample->data);
    if (!st) {
        return base::Error(channel.topic + ": " + st.error().message());
    }
    return {};
}

void BusReplaySink::ready()
{
    if (waited_) return;
    waited_ = true;
    const auto deadline = bus::Clock::now() + match_wait_;
    for (auto& [id, w] : out_) {
        const auto left =
            std::max(bus::Timeout::zero(), std::chrono::duration_cast<bus::Timeout>(deadline - bus::Clock::now()));
        w->writer->wait_for_matched(1, left);
    }
}

void BusReplaySink::restamp(double rate) { restamp_rate_ = rate; }

std::string BusReplaySink::state_key(const Channel& channel, const Message& message)
{
    return state_key_of(channel.topic, message);
}

std::string state_key_of(const std::string& topic, const Message& message)
{
    const BusTopic* t = find_bus_topic(topic);
    if (t == nullptr || !t->ops->has_key) {
        return {};
    }
    bus::OwnedSample s(*t->ops);
    if (!bus::decode(*t->ops, s.data, reinterpret_cast<const char*>(message.data.data()), message.data.size())) {
        return {};
    }
    return key_of(*t, s.data);
}

std::string key_of(const BusTopic& topic, const void* sample)
{
    if (!topic.ops->has_key) return {};
    const std::vector<char> k = bus::encode_key(*topic.ops, sample);
    return std::string(k.begin(), k.end());
}

bool BusReplaySink::wait_for_acknowledgments(bus::Timeout timeout)
{
    const auto deadline = bus::Clock::now() + timeout;
    bool all = true;
    for (auto& [id, o] : out_) {
        if (bus::qos_for(o->topic->intent).reliable) {
            const auto left = std::max(bus::Timeout::zero(), std::chrono::duration_cast<bus::Timeout>(deadline - bus::Clock::now()));
            all = o->writer->wait_for_acknowledgments(left) && all;
        }
    }
    return all;
}

}  // namespace pbi::record
