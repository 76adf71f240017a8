// pbi-latency-plain-fastdds: the floor under pbi-bench-latency's Fast DDS pair, a ping-pong
// written against Fast DDS's own API with fastddsgen's type support (plain_probe.idl) and
// nothing of PBI's bus. Its QoS is the one PBI gives an event topic (bus/qos.hpp: reliable,
// volatile, keep last 256, heartbeat 100 ms) and it answers from the listener, as
// pbi-latency-peer-fastdds does, so that the difference between the two is PBI's code.
//
//   pbi-latency-plain-fastdds --pong                    prints "ready", answers until SIGTERM
//   pbi-latency-plain-fastdds --ping SIZE --seconds S   prints "RESULT count p50 p99 max"
// Domain and partition from PBI_DOMAIN and PBI_PARTITION, as the PBI peers take them.
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <functional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "plain_probePubSubTypes.h"
#include "round_trips.hpp"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using namespace std::chrono_literals;

namespace {

const char* env_or(const char* name, const char* fallback)
{
    const char* v = std::getenv(name);
    return v != nullptr && *v != '\0' ? v : fallback;
}

// One participant with a writer on `out` and a listening reader on `in`.
class Peer final : public fdds::DataReaderListener {
public:
    // Called on the listener's thread with this peer, to answer on.
    using OnProbe = std::function<void(Peer&, plain::Probe&)>;

    Peer(const char* out, const char* in, OnProbe on_probe) : on_probe_(std::move(on_probe))
    {
        auto* factory = fdds::DomainParticipantFactory::get_instance();
        participant_ = factory->create_participant(std::atoi(env_or("PBI_DOMAIN", "0")), fdds::PARTICIPANT_QOS_DEFAULT);
        if (participant_ == nullptr) throw std::runtime_error("Fast DDS refused the participant");
        fdds::TypeSupport type(new plain::ProbePubSubType());
        type.register_type(participant_);
        fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
        fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
        pub_qos.partition().push_back(env_or("PBI_PARTITION", "plain"));
        sub_qos.partition().push_back(env_or("PBI_PARTITION", "plain"));
        auto* publisher = participant_->create_publisher(pub_qos);
        auto* subscriber = participant_->create_subscriber(sub_qos);
        auto* out_topic = participant_->create_topic(out, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
        auto* in_topic = participant_->create_topic(in, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);

        fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
        wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
        wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
        wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
        wq.history().depth = 256;
        wq.resource_limits().max_samples_per_instance = 256;
        wq.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
        writer_ = publisher->create_datawriter(out_topic, wq);

        fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
        rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
        rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
        rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
        rq.history().depth = 256;
        rq.resource_limits().max_samples_per_instance = 256;
        reader_ = subscriber->create_datareader(in_topic, rq, this);
        if (writer_ == nullptr || reader_ == nullptr) throw std::runtime_error("Fast DDS refused the writer or reader");
    }

    Peer(const Peer&) = delete;
    Peer& operator=(const Peer&) = delete;
    ~Peer() override
    {
        reader_->set_listener(nullptr);
        participant_->delete_contained_entities();
        fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }

    // Both ends matched: this writer sees a reader and this reader a writer.
    bool wait_matched(std::chrono::seconds limit)
    {
        const auto deadline = std::chrono::steady_clock::now() + limit;
        while (std::chrono::steady_clock::now() < deadline) {
            fdds::PublicationMatchedStatus pub;
            fdds::SubscriptionMatchedStatus sub;
            writer_->get_publication_matched_status(pub);
            reader_->get_subscription_matched_status(sub);
            if (pub.current_count > 0 && sub.current_count > 0) return true;
            std::this_thread::sleep_for(10ms);
        }
        return false;
    }

    void write(plain::Probe& p) { writer_->write(&p); }

    void on_data_available(fdds::DataReader* reader) override
    {
        fdds::SampleInfo info;
        while (reader->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data) on_probe_(*this, scratch_);
        }
    }

private:
    OnProbe on_probe_;
    plain::Probe scratch_;  // only the listener thread takes into it
    fdds::DomainParticipant* participant_ = nullptr;
    fdds::DataWriter* writer_ = nullptr;
    fdds::DataReader* reader_ = nullptr;
};

int run_pong()
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGINT);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    Peer peer("plain/pong", "plain/ping", [](Peer& self, plain::Probe& p) { self.write(p); });
    std::cout << "ready" << std::endl;
    int sig = 0;
    sigwait(&set, &sig);
    return 0;
}

int run_ping(std::size_t size, double seconds)
{
    pbi::bench::RoundTrips trips{std::chrono::duration<double>(seconds)};
    plain::Probe probe;  // one probe in flight: written by one thread at a time
    probe.payload(std::vector<uint8_t>(pbi::bench::payload_bytes(size), 0xab));
    Peer peer("plain/ping", "plain/pong", [&](Peer& self, plain::Probe& pong) {
        if (auto next = trips.on_pong(pong.seq())) {
            probe.seq(*next);
            self.write(probe);
        }
    });
    if (!peer.wait_matched(20s)) {
        std::cerr << "pbi-latency-plain-fastdds: the pong did not match\n";
        return 1;
    }
    probe.seq(trips.start());
    peer.write(probe);
    if (!trips.wait(30s)) {
        std::cerr << "pbi-latency-plain-fastdds: pong stopped answering\n";
    }
    const pbi::bench::Figures f = trips.figures();
    pbi::bench::print_result(f);
    return f.count > 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("A plain Fast DDS ping-pong, the floor of pbi-bench-latency", "pbi-latency-plain-fastdds");
    bool pong = false;
    std::size_t size = 0;
    double seconds = 5;
    app.add_flag("--pong", pong, "Be the pong process");
    app.add_option("--ping", size, "Be the ping process, with samples of this size");
    app.add_option("--seconds", seconds, "Seconds of ping-pong");
    CLI11_PARSE(app, argc, argv);
    if (pong) return run_pong();
    if (size > 0) return run_ping(size, seconds);
    std::cerr << "pbi-latency-plain-fastdds: --pong or --ping SIZE\n";
    return 2;
}
