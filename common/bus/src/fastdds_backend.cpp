// The bus on eProsima Fast DDS 2.9 (Debian's libfastrtps).
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/md5.h>

#include "backend.hpp"
#include "discovery_graph.hpp"
#include "match_board.hpp"

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastdds::rtps;
namespace rtps = eprosima::fastrtps::rtps;

namespace pbi::bus::detail {

namespace {

std::string to_string(const rtps::GUID_t& guid)
{
    std::ostringstream s;
    s << guid;
    return s.str();
}

std::string guid_hex(const rtps::GUID_t& guid)
{
    unsigned char bytes[16];
    std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), bytes);
    std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), bytes + 12);
    return detail::guid_hex(bytes);
}

// What a listener learns of one match (the peer and whether it came or went), as the set
// of peers the board asks for.
class Peers {
public:
    void update(const rtps::InstanceHandle_t& peer, int32_t change)
    {
        std::lock_guard lock(mutex_);
        const std::string g = guid_hex(rtps::iHandle2GUID(peer));
        if (change > 0) {
            peers_.insert(g);
        } else if (change < 0) {
            peers_.erase(g);
        }
    }
    std::vector<std::string> list() const
    {
        std::lock_guard lock(mutex_);
        return {peers_.begin(), peers_.end()};
    }

private:
    mutable std::mutex mutex_;
    std::set<std::string> peers_;  // guarded by mutex_
};

// One TopicDataType for every PBI type: the CDR bytes come from the fastddsgen types
// through TypeOps, so this and the Cyclone backend put identical bytes on the wire.
class CdrType final : public fdds::TopicDataType {
public:
    explicit CdrType(const TypeOps& ops) : ops_(ops)
    {
        setName(ops.type_name);
        m_typeSize = static_cast<uint32_t>(ops.max_cdr_size + 8);  // + encapsulation and alignment
        m_isGetKeyDefined = ops.has_key;
        // Cyclone drops discovery data that carries Fast DDS type information.
        auto_fill_type_information(false);
        auto_fill_type_object(false);
    }

    bool serialize(void* data, rtps::SerializedPayload_t* payload) override
    {
        const std::size_t n = encode(ops_, data, reinterpret_cast<char*>(payload->data), payload->max_size);
        if (n == 0) {
            return false;
        }
        payload->encapsulation = payload->data[1] == 0 ? CDR_BE : CDR_LE;
        payload->length = static_cast<uint32_t>(n);
        return true;
    }

    bool deserialize(rtps::SerializedPayload_t* payload, void* data) override
    {
        return decode(ops_, data, reinterpret_cast<const char*>(payload->data), payload->length);
    }

    std::function<uint32_t()> getSerializedSizeProvider(void* data) override
    {
        return [this, data] { return static_cast<uint32_t>(encoded_size(ops_, data)); };
    }

    void* createData() override { return ops_.create(); }
    void deleteData(void* data) override { ops_.destroy(data); }

    bool getKey(void* data, rtps::InstanceHandle_t* handle, bool force_md5) override
    {
        if (!ops_.has_key) {
            return false;
        }
        const std::vector<char> key = encode_key(ops_, data);
        // As fastddsgen's generated type support does: the key itself when it always fits
        // in 16 bytes, else its MD5.
        if (force_md5 || ops_.key_max_cdr_size > 16) {
            ::MD5 md5;  // Fast DDS's own, in the global namespace
            md5.init();
            md5.update(reinterpret_cast<const unsigned char*>(key.data()), static_cast<unsigned>(key.size()));
            md5.finalize();
            for (int i = 0; i < 16; ++i) {
                handle->value[i] = md5.digest[i];
            }
        } else {
            for (std::size_t i = 0; i < 16; ++i) {
                handle->value[i] = i < key.size() ? static_cast<rtps::octet>(key[i]) : 0;
            }
        }
        return true;
    }

private:
    const TypeOps& ops_;
};

// Fast DDS's built-in shared-memory transport has a 512 KB segment per participant. Every
// fragment (64 KB) of a sample sent on the host stays in the writer's segment until each
// local reader has taken it, so once a sample is about a quarter of the segment (an
// ArbitrationStatus listing 4,000 tasks, a map of 200 x 500 cells) with two readers, the next
// write reclaims buffers that are still unread; the reader gets the sample only when the
// reliable heartbeat repairs it, 100 ms or more later, and a best-effort one never. In
// the arbiter's 10,000-request burst that left the robot 0.2-0.5 s without a heartbeat on an
// idle host and tripped its 0.6 s deadman on a loaded one. 8 MB holds about sixteen of the
// largest statuses; tmpfs backs only the pages in use.
constexpr uint32_t kSharedMemorySegmentBytes = 8u << 20;

// The built-in transports (shared memory, then UDPv4), the shared memory with the segment above.
void use_large_shared_memory(fdds::DomainParticipantQos& qos)
{
    auto shm = std::make_shared<frtps::SharedMemTransportDescriptor>();
    shm->segment_size(kSharedMemorySegmentBytes);
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(shm);
    qos.transport().user_transports.push_back(std::make_shared<frtps::UDPv4TransportDescriptor>());
}

}  // namespace

class Core final : public fdds::DomainParticipantListener {
public:
    explicit Core(const BusConfig& config)
    {
        auto* factory = fdds::DomainParticipantFactory::get_instance();
        // Entities are enabled as created; a vendor XML profile (FASTRTPS_DEFAULT_PROFILES_FILE)
        // still applies to everything PBI does not set.
        // Loads FASTRTPS_DEFAULT_PROFILES_FILE (or ./DEFAULT_FASTRTPS_PROFILES.xml) into the
        // factory's defaults now: create_participant would load it too, but only after this
        // copy of the defaults was taken, and the profile would not apply.
        factory->load_profiles();
        fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
        qos.name(config.participant_name);
        qos.user_data().data_vec(std::vector<rtps::octet>(config.user_data.begin(), config.user_data.end()));
        const fdds::StatusMask mask = fdds::StatusMask::none();  // discovery callbacks need no mask
        const auto domain = static_cast<fdds::DomainId_t>(config.domain_id);
        const fdds::DomainParticipantQos builtin = qos;
        if (qos.transport().use_builtin_transports) {  // a profile that names its own transports keeps them
            use_large_shared_memory(qos);
        }
        participant_ = factory->create_participant(domain, qos, this, mask);
        if (participant_ == nullptr && !qos.transport().use_builtin_transports) {
            std::fprintf(stderr, "pbi-bus: %s: Fast DDS refused the participant with a %u-byte shared-memory "
                                 "segment; trying its built-in transports\n",
                         config.participant_name.c_str(), kSharedMemorySegmentBytes);
            participant_ = factory->create_participant(domain, builtin, this, mask);
        }
        if (participant_ == nullptr) {
            throw ConfigError("Fast DDS refused to create a participant in domain " +
                              std::to_string(config.domain_id));
        }
        fdds::PublisherQos pub_qos = participant_->get_default_publisher_qos();
        fdds::SubscriberQos sub_qos = participant_->get_default_subscriber_qos();
        if (!config.partition.empty()) {
            pub_qos.partition().push_back(config.partition.c_str());
            sub_qos.partition().push_back(config.partition.c_str());
        }
        publisher_ = participant_->create_publisher(pub_qos);
        subscriber_ = participant_->create_subscriber(sub_qos);
        if (publisher_ == nullptr || subscriber_ == nullptr) {
            shutdown();
            throw ConfigError("Fast DDS refused to create a publisher or subscriber for partition '" +
                              config.partition + "'");
        }
    }

    ~Core() override
    {
        board_.reset();  // its reader and writer go before the participant
        shutdown();
    }

    // Readiness on both sides of a match (match_board.hpp), started on first use.
    MatchBoard& board();

    // Readers and writers of a topic share one Topic entity; its type is registered once.
    fdds::Topic* topic(const char* name, const TypeOps& ops)
    {
        std::lock_guard lock(mutex_);
        if (auto it = topics_.find(name); it != topics_.end()) {
            if (it->second->get_type_name() != ops.type_name) {
                throw ConfigError(std::string("topic '") + name + "' is already used with type " +
                                  it->second->get_type_name() + ", not " + ops.type_name);
            }
            return it->second;
        }
        if (participant_->find_type(ops.type_name).empty()) {
            fdds::TypeSupport type(new CdrType(ops));
            if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
                throw ConfigError(std::string("Fast DDS refused to register type ") + ops.type_name);
            }
        }
        fdds::Topic* t = participant_->create_topic(name, ops.type_name, participant_->get_default_topic_qos());
        if (t == nullptr) {
            throw ConfigError(std::string("Fast DDS refused to create topic '") + name + "'");
        }
        topics_.emplace(name, t);
        return t;
    }

    fdds::Publisher* publisher() const { return publisher_; }
    fdds::Subscriber* subscriber() const { return subscriber_; }

    const DiscoveryGraph& graph() const { return graph_; }
    std::string guid() const { return guid_hex(participant_->guid()); }

    // DomainParticipantListener: the discovery graph for `pbi topic list`.
    void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override
    {
        const std::string prefix = guid_prefix(to_string(info.info.m_guid));
        if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
            info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) {
            const auto& data = info.info.m_userData.data_vec();
            graph_.set_participant(prefix, info.info.m_participantName.to_string(), std::string(data.begin(), data.end()));
        } else {
            graph_.remove_participant(prefix);
        }
    }

#if HAVE_SECURITY
    // A remote participant that fails DDS-Security authentication matches nothing, silently
    // but for this line. PBI_BUS_TRACE=1 also reports each one authenticated.
    void onParticipantAuthentication(fdds::DomainParticipant* self, rtps::ParticipantAuthenticationInfo&& info) override
    {
        const bool ok = info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
        static const bool trace = std::getenv("PBI_BUS_TRACE") != nullptr;
        if (!ok || trace) {
            std::fprintf(stderr, "pbi-bus: %s: participant %s %s\n", self->get_qos().name().to_string().c_str(),
                         to_string(info.guid).c_str(), ok ? "authenticated" : "failed DDS-Security authentication");
        }
    }
#endif

    void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override
    {
        const bool present = info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER ||
                             info.status == rtps::WriterDiscoveryInfo::CHANGED_QOS_WRITER;
        note_endpoint(EndpointInfo::Kind::kPublisher, present, info.info.guid(), info.info.topicName().to_string(),
                      info.info.typeName().to_string(), info.info.m_qos.m_partition.names());
    }

    void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override
    {
        const bool present = info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER ||
                             info.status == rtps::ReaderDiscoveryInfo::CHANGED_QOS_READER;
        note_endpoint(EndpointInfo::Kind::kSubscriber, present, info.info.guid(), info.info.topicName().to_string(),
                      info.info.typeName().to_string(), info.info.m_qos.m_partition.names());
    }

private:
    static std::string guid_prefix(const std::string& guid) { return guid.substr(0, guid.find('|')); }

    void note_endpoint(EndpointInfo::Kind kind, bool present, const rtps::GUID_t& guid, std::string topic,
                       std::string type, const std::vector<std::string>& partitions)
    {
        const std::string id = to_string(guid);
        if (!present) {
            graph_.remove_endpoint(id);
            return;
        }
        std::string partition;
        for (const auto& p : partitions) {
            partition += (partition.empty() ? "" : ",") + p;
        }
        graph_.set_endpoint(id, guid_prefix(id),
                            EndpointInfo{kind, std::move(topic), std::move(type), "", guid_hex(guid), partition, ""});
    }

    void shutdown()
    {
        if (participant_ == nullptr) {
            return;
        }
        // Deleting the participant before exit also removes its shared-memory segments.
        participant_->set_listener(nullptr);
        participant_->delete_contained_entities();
        fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
        participant_ = nullptr;
    }

    fdds::DomainParticipant* participant_ = nullptr;
    fdds::Publisher* publisher_ = nullptr;
    fdds::Subscriber* subscriber_ = nullptr;
    std::mutex mutex_;
    std::map<std::string, fdds::Topic*> topics_;  // guarded by mutex_
    DiscoveryGraph graph_;                        // participants by GUID prefix
    std::mutex board_mutex_;
    std::unique_ptr<MatchBoard> board_;  // guarded by board_mutex_ until made
};

namespace {

void apply(const Qos& q, fdds::ReliabilityQosPolicy& reliability, fdds::DurabilityQosPolicy& durability,
           fdds::HistoryQosPolicy& history, fdds::ResourceLimitsQosPolicy& limits)
{
    reliability.kind = q.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    durability.kind = q.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
    history.kind = q.keep_all ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
    history.depth = q.keep_all ? 1 : q.depth;
    // Fast DDS defaults to 10 instances and 5000 samples; PBI has as many instances as
    // robots or programs, and a command queue must never refuse a sample.
    limits.max_instances = 0;  // <= 0: unlimited
    limits.max_samples = 0;
    limits.max_samples_per_instance = q.keep_all ? 0 : q.depth;
}

class FastWriter final : public Writer, public fdds::DataWriterListener {
public:
    // `board`: whether wait_for_matched waits for the readers to announce this writer.
    FastWriter(std::shared_ptr<Core> core, const char* topic, Intent intent, const TypeOps& ops, bool board)
        : core_(std::move(core)), ops_(ops),
          local_(board ? core_->board().add([this] { return peers_.list(); }) : nullptr)
    {
        fdds::Topic* t = core_->topic(topic, ops);
        fdds::DataWriterQos qos = core_->publisher()->get_default_datawriter_qos();
        apply(qos_for(intent), qos.reliability(), qos.durability(), qos.history(), qos.resource_limits());
        // A full reliable history makes write() wait for acknowledgements this long.
        qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(5, 0);
        qos.reliable_writer_qos().times.heartbeatPeriod =
            eprosima::fastrtps::Duration_t(0, static_cast<uint32_t>(kHeartbeatPeriodMs) * 1'000'000u);
        // A writer that goes away (a service restarting) must not delete its instances.
        qos.writer_data_lifecycle().autodispose_unregistered_instances = false;
        writer_ = core_->publisher()->create_datawriter(t, qos, this, fdds::StatusMask::publication_matched());
        if (writer_ == nullptr) {
            throw ConfigError(std::string("Fast DDS refused to create a writer on '") + topic + "'");
        }
        if (local_) {
            core_->board().set_guid(local_, guid_hex(writer_->guid()));
        }
    }
    ~FastWriter() override
    {
        if (local_) {
            core_->board().remove(local_);
        }
        writer_->set_listener(nullptr);
        core_->publisher()->delete_datawriter(writer_);
    }

    Status write(const void* sample) override
    {
        if (writer_->write(const_cast<void*>(sample))) {
            return {};
        }
        return base::Error(std::string("write of ") + ops_.type_name + " on '" + writer_->get_topic()->get_name() +
                           "' failed: Fast DDS refused it (sample larger than the transport allows, or no "
                           "acknowledgement within 5 s)");
    }

    Status dispose(const void* sample) override
    {
        const auto rc = writer_->dispose(const_cast<void*>(sample), fdds::HANDLE_NIL);
        if (rc == ReturnCode_t::RETCODE_OK) {
            return {};
        }
        return base::Error(std::string("dispose on '") + writer_->get_topic()->get_name() +
                           "' failed: Fast DDS return code " + std::to_string(rc()));
    }

    std::size_t matched() const override { return matched_.get(); }
    std::string guid() const override { return guid_hex(writer_->guid()); }
    bool wait_for_matched(std::size_t count, Timeout timeout) const override
    {
        return local_ ? core_->board().wait_confirmed(local_, count, timeout) : matched_.wait_for(count, timeout);
    }

    bool wait_for_acknowledgments(Timeout timeout) override
    {
        const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
        const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ns / 1000000000),
                                               static_cast<uint32_t>(ns % 1000000000));
        return writer_->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
    }

    void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override
    {
        matched_.set(status.current_count);
        if (local_) {
            peers_.update(status.last_subscription_handle, status.current_count_change);
            core_->board().changed(local_);
        }
    }

private:
    const std::shared_ptr<Core> core_;
    const TypeOps& ops_;
    Peers peers_;
    const std::shared_ptr<MatchBoard::Local> local_;
    fdds::DataWriter* writer_ = nullptr;
    MatchCounter matched_;
};

class FastReader final : public Reader, public fdds::DataReaderListener {
public:
    // `board`: whether wait_for_matched waits for the writers to announce this reader.
    FastReader(std::shared_ptr<Core> core, const char* topic, Intent intent, const TypeOps& ops, SampleHandler handler,
               bool board)
        : core_(std::move(core)), ops_(ops), handler_(std::move(handler)), scratch_(ops.create()),
          local_(board ? core_->board().add([this] { return peers_.list(); }) : nullptr)
    {
        fdds::Topic* t = core_->topic(topic, ops);
        fdds::DataReaderQos qos = core_->subscriber()->get_default_datareader_qos();
        apply(qos_for(intent), qos.reliability(), qos.durability(), qos.history(), qos.resource_limits());
        if (qos_for(intent).keep_all) qos.resource_limits().max_samples_per_instance = qos_for(intent).reader_backlog;
        reader_ = core_->subscriber()->create_datareader(
            t, qos, this, fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
        if (reader_ == nullptr) {
            ops_.destroy(scratch_);
            throw ConfigError(std::string("Fast DDS refused to create a reader on '") + topic + "'");
        }
        if (local_) {
            core_->board().set_guid(local_, guid_hex(reader_->guid()));
        }
    }
    ~FastReader() override
    {
        if (local_) {
            core_->board().remove(local_);
        }
        reader_->set_listener(nullptr);
        {
            // Wait for a callback in flight before the handler goes away.
            std::lock_guard lock(dispatch_mutex_);
        }
        core_->subscriber()->delete_datareader(reader_);
        ops_.destroy(scratch_);
    }

    bool take(void* sample, SampleInfo& info) override { return take_from(reader_, sample, info); }

    // The listener may fire while create_datareader is still returning, before reader_
    // is set, so callbacks use the reader they are given.
    bool take_from(fdds::DataReader* reader, void* sample, SampleInfo& info)
    {
        fdds::SampleInfo si;
        while (reader->take_next_sample(sample, &si) == ReturnCode_t::RETCODE_OK) {
            if (si.valid_data) {
                remember_key(si.instance_handle, sample);
                fill(si, info);
                return true;
            }
            // Invalid samples report disposals; a writer going away (no writers) is not one.
            if (si.instance_state == fdds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) {
                recall_key(si.instance_handle, sample);
                fill(si, info);
                return true;
            }
        }
        return false;
    }

    bool wait_for_data(Timeout timeout) override
    {
        std::unique_lock lock(data_mutex_);
        const uint64_t seen = arrivals_;
        return data_arrived_.wait_for(lock, timeout, [&] { return arrivals_ != seen; });
    }

    std::size_t matched() const override { return matched_.get(); }
    std::string guid() const override { return guid_hex(reader_->guid()); }
    bool wait_for_matched(std::size_t count, Timeout timeout) const override
    {
        return local_ ? core_->board().wait_confirmed(local_, count, timeout) : matched_.wait_for(count, timeout);
    }

    void on_data_available(fdds::DataReader* reader) override
    {
        if (handler_) {
            std::lock_guard lock(dispatch_mutex_);
            SampleInfo info;
            while (take_from(reader, scratch_, info)) {
                try {
                    handler_(scratch_, info);
                } catch (const std::exception& e) {
                    // A faulty handler must not take the middleware's thread down with it.
                    std::fprintf(stderr, "pbi-bus: handler for '%s' threw: %s\n",
                                 reader->get_topicdescription()->get_name().c_str(), e.what());
                }
            }
            return;
        }
        {
            std::lock_guard lock(data_mutex_);
            ++arrivals_;
        }
        data_arrived_.notify_all();
    }

    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override
    {
        matched_.set(status.current_count);
        if (local_) {
            peers_.update(status.last_publication_handle, status.current_count_change);
            core_->board().changed(local_);
        }
    }

private:
    // Fast DDS 2.9 cannot give an instance's key (get_key_value is unsupported), so the
    // reader keeps the key of each instance it has seen, for a disposal to carry.
    void remember_key(const rtps::InstanceHandle_t& instance, const void* sample)
    {
        if (!ops_.has_key) return;
        std::lock_guard lock(keys_mutex_);
        if (keys_.count(instance) == 0) keys_.emplace(instance, encode_key_payload(ops_, sample));
    }
    // `sample` becomes a default one with the disposed instance's key fields.
    void recall_key(const rtps::InstanceHandle_t& instance, void* sample)
    {
        const OwnedSample fresh(ops_);
        ops_.assign(sample, fresh.data);
        std::lock_guard lock(keys_mutex_);
        const auto it = keys_.find(instance);
        if (it == keys_.end()) return;
        decode_prefix(ops_, sample, reinterpret_cast<const char*>(it->second.data()), it->second.size());
        keys_.erase(it);
    }

    static void fill(const fdds::SampleInfo& si, SampleInfo& info)
    {
        info.source_timestamp_ns = si.source_timestamp.to_ns();
        info.valid_data = si.valid_data;
        std::ostringstream guid;
        guid << rtps::iHandle2GUID(si.publication_handle);
        info.writer = guid.str();
    }

    const std::shared_ptr<Core> core_;
    const TypeOps& ops_;
    const SampleHandler handler_;
    void* const scratch_;  // the sample push mode hands to the handler
    Peers peers_;
    const std::shared_ptr<MatchBoard::Local> local_;
    fdds::DataReader* reader_ = nullptr;
    MatchCounter matched_;
    std::mutex dispatch_mutex_;  // held while the handler runs
    std::mutex keys_mutex_;
    std::map<rtps::InstanceHandle_t, std::vector<unsigned char>> keys_;  // guarded by keys_mutex_
    std::mutex data_mutex_;
    std::condition_variable data_arrived_;
    uint64_t arrivals_ = 0;  // guarded by data_mutex_
};

}  // namespace

MatchBoard& Core::board()
{
    std::lock_guard lock(board_mutex_);
    if (!board_) {
        board_ = make_match_board<FastWriter, FastReader>(this);
    }
    return *board_;
}

std::shared_ptr<Core> make_core(const BusConfig& config) { return std::make_shared<Core>(config); }

std::unique_ptr<Writer> make_writer(const std::shared_ptr<Core>& core, const char* topic, Intent intent,
                                    const TypeOps& ops)
{
    return std::make_unique<FastWriter>(core, topic, intent, ops, proves_matches(intent));
}

std::unique_ptr<Reader> make_reader(const std::shared_ptr<Core>& core, const char* topic, Intent intent,
                                    const TypeOps& ops, SampleHandler handler)
{
    return std::make_unique<FastReader>(core, topic, intent, ops, std::move(handler), proves_matches(intent));
}

std::vector<EndpointInfo> endpoints(const Core& core) { return core.graph().endpoints(); }

bool wait_for_endpoints(const Core& core, const std::function<bool(const std::vector<EndpointInfo>&)>& pred,
                        Timeout timeout)
{
    return core.graph().wait_for(pred, timeout);
}

const char* vendor_name() { return "fastdds"; }

std::string participant_guid(const Core& core) { return core.guid(); }

}  // namespace pbi::bus::detail
