// pbi-latency-plain-fastdds: the floor under pbi-bench-latency's Fast DDS pair, a ping-pong
// written against Fast DDS's own API with fastddsgen's type support (plain_probe.idl) and
// nothing of PBI's bus. Its QoS is the one PBI gives an event topic (bus/qos.hpp: reliable,
// volatile, keep last 256, heartbeat 100 ms) and it answers from the listener, as
// pbi-latency-peer-fastdds does, so that the difference between the two is PBI's code.
//
//   pbi-latency-plain-fastdds --pong | --ping SIZE --seconds S   (plain_roles.hpp)
// Domain and partition from PBI_DOMAIN and PBI_PARTITION, as the PBI peers take them.
#include <cstdlib>
#include <functional>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "plain_probePubSubTypes.h"
#include "plain_roles.hpp"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using namespace std::chrono_literals;

namespace {

// PBI's event QoS (bus/qos.hpp; its depth 256), for a writer's or a reader's QoS.
template <class Qos>
Qos event_qos(Qos q, int depth)
{
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = depth;
    q.resource_limits().max_samples_per_instance = depth;
    return q;
}

// One participant with a writer on `out` and a listening reader on `in`; both listeners
// keep its Matches.
class Peer final : public fdds::DataReaderListener, public fdds::DataWriterListener {
public:
    // Called on the listener's thread with this peer, to answer on.
    using OnProbe = std::function<void(Peer&, plain::Probe&)>;

    Peer(const char* out, const char* in, int depth, OnProbe on_probe) : on_probe_(std::move(on_probe))
    {
        auto* factory = fdds::DomainParticipantFactory::get_instance();
        participant_ = factory->create_participant(std::atoi(pbi::bench::env_or("PBI_DOMAIN", "0")), fdds::PARTICIPANT_QOS_DEFAULT);
        if (participant_ == nullptr) throw std::runtime_error("Fast DDS refused the participant");
        fdds::TypeSupport type(new plain::ProbePubSubType());
        type.register_type(participant_);
        fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
        fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
        pub_qos.partition().push_back(pbi::bench::env_or("PBI_PARTITION", "plain"));
        sub_qos.partition().push_back(pbi::bench::env_or("PBI_PARTITION", "plain"));
        auto* publisher = participant_->create_publisher(pub_qos);
        auto* subscriber = participant_->create_subscriber(sub_qos);
        auto* out_topic = participant_->create_topic(out, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
        auto* in_topic = participant_->create_topic(in, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);

        fdds::DataWriterQos wq = event_qos(fdds::DATAWRITER_QOS_DEFAULT, depth);
        wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
        writer_ = publisher->create_datawriter(out_topic, wq, static_cast<fdds::DataWriterListener*>(this));

        reader_ = subscriber->create_datareader(in_topic, event_qos(fdds::DATAREADER_QOS_DEFAULT, depth),
                                                static_cast<fdds::DataReaderListener*>(this));
        if (writer_ == nullptr || reader_ == nullptr) throw std::runtime_error("Fast DDS refused the writer or reader");
    }

    Peer(const Peer&) = delete;
    Peer& operator=(const Peer&) = delete;
    ~Peer() override
    {
        reader_->set_listener(nullptr);
        writer_->set_listener(nullptr);
        participant_->delete_contained_entities();
        fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }

    pbi::bench::Matches& matches() { return matches_; }

    void write(plain::Probe& p) { writer_->write(&p); }

    void on_data_available(fdds::DataReader* reader) override
    {
        fdds::SampleInfo info;
        while (reader->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data) on_probe_(*this, scratch_);
        }
    }

    void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) override
    {
        matches_.writer(status.current_count);
    }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override
    {
        matches_.reader(status.current_count);
    }

private:
    OnProbe on_probe_;
    pbi::bench::Matches matches_;
    plain::Probe scratch_;  // only the listener thread takes into it
    fdds::DomainParticipant* participant_ = nullptr;
    fdds::DataWriter* writer_ = nullptr;
    fdds::DataReader* reader_ = nullptr;
};

}  // namespace

int main(int argc, char** argv)
{
    return pbi::bench::plain_peer_main<Peer, plain::Probe>(
        argc, argv, "pbi-latency-plain-fastdds",
        {.fill_payload = [](plain::Probe& p, std::size_t n) { p.payload(std::vector<uint8_t>(n, 0xab)); },
         .seq = [](const plain::Probe& p) { return p.seq(); },
         .set_seq = [](plain::Probe& p, uint32_t seq) { p.seq(seq); }});
}
