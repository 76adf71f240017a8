// pbi-latency-plain-cyclonedds: the floor under pbi-bench-latency's Cyclone DDS pair, a
// ping-pong written against Cyclone DDS's own C API with idlc's type support
// (plain_probe.idl) and nothing of PBI's bus. Its QoS is the one PBI gives an event topic
// (bus/qos.hpp: reliable, volatile, keep last 256, XCDR1) and it answers from the listener,
// as pbi-latency-peer-cyclonedds does, so that the difference between the two is PBI's code.
// ddsperf, the other yardstick, is Cyclone's own tool with its own type and threads.
//
//   pbi-latency-plain-cyclonedds --pong | --ping SIZE --seconds S   (plain_roles.hpp)
// Domain and partition from PBI_DOMAIN and PBI_PARTITION, as the PBI peers take them.
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <dds/dds.h>

#include "plain_probe.h"
#include "plain_roles.hpp"

using namespace std::chrono_literals;

namespace {

// One participant with a writer on `out` and a listening reader on `in`; both listeners
// keep its Matches.
class Peer {
public:
    // Called on the listener's thread with this peer, to answer on.
    using OnProbe = std::function<void(Peer&, plain_Probe&)>;

    Peer(const char* out, const char* in, int depth, OnProbe on_probe) : on_probe_(std::move(on_probe))
    {
        participant_ = dds_create_participant(static_cast<dds_domainid_t>(std::atoi(pbi::bench::env_or("PBI_DOMAIN", "0"))),
                                              nullptr, nullptr);
        if (participant_ < 0) throw std::runtime_error(std::string("Cyclone DDS: ") + dds_strretcode(participant_));
        dds_qos_t* group = dds_create_qos();
        dds_qset_partition1(group, pbi::bench::env_or("PBI_PARTITION", "plain"));
        const dds_entity_t publisher = dds_create_publisher(participant_, group, nullptr);
        const dds_entity_t subscriber = dds_create_subscriber(participant_, group, nullptr);
        dds_delete_qos(group);
        dds_qos_t* qos = dds_create_qos();
        dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(5));
        dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
        dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
        const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
        dds_qset_data_representation(qos, 1, &xcdr1);
        const dds_entity_t out_topic = dds_create_topic(participant_, &plain_Probe_desc, out, nullptr, nullptr);
        const dds_entity_t in_topic = dds_create_topic(participant_, &plain_Probe_desc, in, nullptr, nullptr);
        dds_listener_t* l = dds_create_listener(this);
        dds_lset_publication_matched(l, [](dds_entity_t, const dds_publication_matched_status_t st, void* self) {
            static_cast<Peer*>(self)->matches_.writer(static_cast<int>(st.current_count));
        });
        writer_ = dds_create_writer(publisher, out_topic, qos, l);
        dds_delete_listener(l);
        l = dds_create_listener(this);
        dds_lset_subscription_matched(l, [](dds_entity_t, const dds_subscription_matched_status_t st, void* self) {
            static_cast<Peer*>(self)->matches_.reader(static_cast<int>(st.current_count));
        });
        dds_lset_data_available(l, [](dds_entity_t r, void* self) { static_cast<Peer*>(self)->on_data(r); });
        reader_ = dds_create_reader(subscriber, in_topic, qos, l);
        dds_delete_listener(l);
        dds_delete_qos(qos);
        if (writer_ < 0 || reader_ < 0) throw std::runtime_error("Cyclone DDS refused the writer or reader");
    }

    ~Peer() { dds_delete(participant_); }
    Peer(const Peer&) = delete;
    Peer& operator=(const Peer&) = delete;

    pbi::bench::Matches& matches() { return matches_; }

    void write(const plain_Probe& p) { dds_write(writer_, &p); }

private:
    void on_data(dds_entity_t reader)
    {
        void* samples[1] = {nullptr};  // loaned by Cyclone
        dds_sample_info_t info;
        while (dds_take(reader, samples, &info, 1, 1) == 1) {
            if (info.valid_data) on_probe_(*this, *static_cast<plain_Probe*>(samples[0]));
            dds_return_loan(reader, samples, 1);
            samples[0] = nullptr;
        }
    }

    OnProbe on_probe_;
    pbi::bench::Matches matches_;
    dds_entity_t participant_ = 0;
    dds_entity_t writer_ = 0;
    dds_entity_t reader_ = 0;
};

}  // namespace

int main(int argc, char** argv)
{
    std::vector<uint8_t> payload;  // the ping's probe points into it
    return pbi::bench::plain_peer_main<Peer, plain_Probe>(argc, argv, "pbi-latency-plain-cyclonedds",
                                                          {.fill_payload =
                                                               [&](plain_Probe& p, std::size_t n) {
                                                                   payload.assign(n, 0xab);
                                                                   p.payload._buffer = payload.data();
                                                                   p.payload._length = p.payload._maximum =
                                                                       static_cast<uint32_t>(n);
                                                                   p.payload._release = false;
                                                               },
                                                           .seq = [](const plain_Probe& p) { return p.seq; },
                                                           .set_seq = [](plain_Probe& p, uint32_t seq) { p.seq = seq; }});
}
