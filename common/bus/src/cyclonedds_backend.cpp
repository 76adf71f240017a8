// The bus on Eclipse Cyclone DDS 0.10 (Debian's C API).
//
// Cyclone learns about a type through a `ddsi_sertype` and carries samples as
// `ddsi_serdata`. Ours hold the CDR bytes that the fastddsgen types produce (TypeOps),
// so a sample written here is byte for byte what the Fast DDS backend writes; writes go
// through dds_writecdr and reads through dds_takecdr, and Cyclone never touches a C++
// sample itself.
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_sertype.h>
#include <dds/ddsi/q_radmin.h>
#include <dds/ddsrt/md5.h>

#include "backend.hpp"
#include "discovery_graph.hpp"
#include "match_board.hpp"

namespace pbi::bus::detail {

namespace {

// ---------------------------------------------------------------- type support

struct Sertype : ddsi_sertype {
    const TypeOps* ops;
};

struct Serdata : ddsi_serdata {
    std::vector<unsigned char> bytes;  // encapsulation + CDR; for a key serdata, the key only
    unsigned char keyhash[16] = {};
    std::vector<char> key;             // key fields, big-endian CDR (empty if only a hash is known)
    void* sample = nullptr;            // decoded sample, when decoding was needed for the key
    ~Serdata()
    {
        if (sample != nullptr) {
            static_cast<const Sertype*>(type)->ops->destroy(sample);
        }
    }
};

const TypeOps& ops_of(const ddsi_sertype* t) { return *static_cast<const Sertype*>(t)->ops; }

// The key hash of the RTPS specification, as Fast DDS computes it: the big-endian key
// itself when the key can never exceed 16 bytes, else its MD5.
void set_key(Serdata* d, std::vector<char> key)
{
    const TypeOps& ops = ops_of(d->type);
    std::memset(d->keyhash, 0, sizeof d->keyhash);
    if (ops.key_max_cdr_size > 16) {
        ddsrt_md5_state_t md5;
        ddsrt_md5_init(&md5);
        ddsrt_md5_append(&md5, reinterpret_cast<const ddsrt_md5_byte_t*>(key.data()),
                         static_cast<unsigned>(key.size()));
        ddsrt_md5_finish(&md5, d->keyhash);
    } else {
        std::memcpy(d->keyhash, key.data(), std::min<std::size_t>(16, key.size()));
    }
    d->key = std::move(key);
    uint32_t h = 2166136261u;  // FNV-1a over the key hash
    for (unsigned char b : d->keyhash) {
        h = (h ^ b) * 16777619u;
    }
    d->hash = h ^ d->type->serdata_basehash;
}

Serdata* new_serdata(const ddsi_sertype* type, ddsi_serdata_kind kind)
{
    auto* d = new Serdata();
    ddsi_serdata_init(d, type, kind);
    return d;
}

// The payload is complete here; work out the key from it.
ddsi_serdata* finish_received(Serdata* d)
{
    const TypeOps& ops = ops_of(d->type);
    if (!ops.has_key) {
        d->hash = d->type->serdata_basehash;
        return d;
    }
    d->sample = ops.create();
    const auto* data = reinterpret_cast<const char*>(d->bytes.data());
    // Key fields come first in every PBI type (tests/unit/bus checks the IDL), so a
    // key-only payload decodes as the first fields of a sample.
    const bool ok = d->kind == SDK_DATA ? decode(ops, d->sample, data, d->bytes.size())
                                        : decode_prefix(ops, d->sample, data, d->bytes.size());
    if (!ok) {
        std::fprintf(stderr, "pbi-bus: dropped a malformed %s sample of %zu bytes\n", ops.type_name, d->bytes.size());
        delete d;
        return nullptr;
    }
    set_key(d, encode_key(ops, d->sample));
    return d;
}

uint32_t sd_get_size(const ddsi_serdata* d) { return static_cast<uint32_t>(static_cast<const Serdata*>(d)->bytes.size()); }

void sd_free(ddsi_serdata* d) { delete static_cast<Serdata*>(d); }

ddsi_serdata* sd_from_ser(const ddsi_sertype* type, ddsi_serdata_kind kind, const nn_rdata* fragchain, size_t size)
{
    auto* d = new_serdata(type, kind);
    d->bytes.resize(size);
    uint32_t off = 0;
    for (; fragchain != nullptr; fragchain = fragchain->nextfrag) {
        if (fragchain->maxp1 > off) {
            const unsigned char* payload = NN_RMSG_PAYLOADOFF(fragchain->rmsg, NN_RDATA_PAYLOAD_OFF(fragchain));
            const uint32_t end = std::min<uint32_t>(fragchain->maxp1, static_cast<uint32_t>(size));
            if (end > off) {
                std::memcpy(d->bytes.data() + off, payload + off - fragchain->min, end - off);
                off = end;
            }
        }
    }
    return finish_received(d);
}

ddsi_serdata* sd_from_ser_iov(const ddsi_sertype* type, ddsi_serdata_kind kind, ddsrt_msg_iovlen_t niov,
                              const ddsrt_iovec_t* iov, size_t size)
{
    auto* d = new_serdata(type, kind);
    d->bytes.reserve(size);
    for (ddsrt_msg_iovlen_t i = 0; i < niov; ++i) {
        const auto* p = static_cast<const unsigned char*>(iov[i].iov_base);
        d->bytes.insert(d->bytes.end(), p, p + iov[i].iov_len);
    }
    d->bytes.resize(size);
    return finish_received(d);
}

ddsi_serdata* sd_from_keyhash(const ddsi_sertype* type, const ddsi_keyhash* keyhash)
{
    auto* d = new_serdata(type, SDK_KEY);
    std::memcpy(d->keyhash, keyhash->value, 16);
    uint32_t h = 2166136261u;
    for (unsigned char b : d->keyhash) {
        h = (h ^ b) * 16777619u;
    }
    d->hash = h ^ type->serdata_basehash;
    return d;
}

ddsi_serdata* sd_from_sample(const ddsi_sertype* type, ddsi_serdata_kind kind, const void* sample)
{
    const TypeOps& ops = ops_of(type);
    auto* d = new_serdata(type, kind);
    if (kind == SDK_DATA) {
        d->bytes.resize(encoded_size(ops, sample));
        if (encode(ops, sample, reinterpret_cast<char*>(d->bytes.data()), d->bytes.size()) == 0) {
            delete d;
            return nullptr;
        }
    } else {
        d->bytes = encode_key_payload(ops, sample);
        // Fast DDS 2.9 takes a key-only payload of at most 16 bytes for the key hash itself
        // (a dispose of program "one" would name no instance it knows); past 16 it reads
        // the key hash Cyclone sends beside it (make_domain). Readers here decode the key
        // fields and ignore the padding.
        if (d->bytes.size() <= 16) {
            d->bytes.resize(20, 0);
        }
    }
    if (ops.has_key) {
        set_key(d, encode_key(ops, sample));
    } else {
        d->hash = type->serdata_basehash;
    }
    return d;
}

void sd_to_ser(const ddsi_serdata* d, size_t off, size_t sz, void* buf)
{
    const auto& bytes = static_cast<const Serdata*>(d)->bytes;
    std::memset(buf, 0, sz);
    if (off < bytes.size()) {
        std::memcpy(buf, bytes.data() + off, std::min(sz, bytes.size() - off));
    }
}

ddsi_serdata* sd_to_ser_ref(const ddsi_serdata* d, size_t off, size_t sz, ddsrt_iovec_t* ref)
{
    auto* s = const_cast<Serdata*>(static_cast<const Serdata*>(d));
    // Cyclone may ask for up to 4-byte alignment past the end.
    if (s->bytes.size() < off + sz) {
        s->bytes.resize(off + sz, 0);
    }
    ref->iov_base = s->bytes.data() + off;
    ref->iov_len = static_cast<ddsrt_iov_len_t>(sz);
    return ddsi_serdata_ref(d);
}

void sd_to_ser_unref(ddsi_serdata* d, const ddsrt_iovec_t*) { ddsi_serdata_unref(d); }

bool sd_to_sample(const ddsi_serdata* d, void* sample, void**, void*)
{
    const auto* s = static_cast<const Serdata*>(d);
    const TypeOps& ops = ops_of(d->type);
    if (s->sample != nullptr) {
        ops.assign(sample, s->sample);
        return true;
    }
    if (d->kind != SDK_DATA) {
        return true;  // only a key hash: the sample stays default
    }
    return decode(ops, sample, reinterpret_cast<const char*>(s->bytes.data()), s->bytes.size());
}

// An instance's key for Cyclone's instance table. It has no type (Cyclone clears it), so
// it keeps its key fields as a payload of their own (encapsulation + CDR): what a reader
// is given with the instance's disposal (sd_untyped_to_sample).
ddsi_serdata* sd_to_untyped(const ddsi_serdata* d)
{
    const auto* s = static_cast<const Serdata*>(d);
    auto* u = new_serdata(d->type, SDK_KEY);
    std::memcpy(u->keyhash, s->keyhash, 16);
    u->key = s->key;
    u->hash = d->hash;
    const TypeOps& ops = ops_of(d->type);
    if (s->sample != nullptr) {
        u->bytes = encode_key_payload(ops, s->sample);
    } else if (d->kind == SDK_KEY) {
        u->bytes = s->bytes;  // already the key fields alone
    } else if (ops.has_key) {
        const OwnedSample full(ops);
        if (decode(ops, full.data, reinterpret_cast<const char*>(s->bytes.data()), s->bytes.size())) {
            u->bytes = encode_key_payload(ops, full.data);
        }
    }
    return u;
}

// The key fields of an untyped instance key into `sample` (its other fields untouched).
bool key_fields_to_sample(const TypeOps& ops, const ddsi_serdata* d, void* sample)
{
    const auto& bytes = static_cast<const Serdata*>(d)->bytes;
    return bytes.empty() || decode_prefix(ops, sample, reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

bool sd_untyped_to_sample(const ddsi_sertype* type, const ddsi_serdata* d, void* sample, void**, void*)
{
    return key_fields_to_sample(ops_of(type), d, sample);
}

bool sd_eqkey(const ddsi_serdata* a, const ddsi_serdata* b)
{
    return std::memcmp(static_cast<const Serdata*>(a)->keyhash, static_cast<const Serdata*>(b)->keyhash, 16) == 0;
}

size_t sd_print(const ddsi_sertype* type, const ddsi_serdata* d, char* buf, size_t size)
{
    return static_cast<size_t>(std::snprintf(buf, size, "%s (%zu bytes)", ops_of(type).type_name,
                                             static_cast<const Serdata*>(d)->bytes.size()));
}

void sd_get_keyhash(const ddsi_serdata* d, ddsi_keyhash* buf, bool force_md5)
{
    const auto* s = static_cast<const Serdata*>(d);
    if (force_md5 && ops_of(d->type).key_max_cdr_size <= 16 && !s->key.empty()) {
        ddsrt_md5_state_t md5;
        ddsrt_md5_init(&md5);
        ddsrt_md5_append(&md5, reinterpret_cast<const ddsrt_md5_byte_t*>(s->key.data()),
                         static_cast<unsigned>(s->key.size()));
        ddsrt_md5_finish(&md5, buf->value);
        return;
    }
    std::memcpy(buf->value, s->keyhash, 16);
}

const ddsi_serdata_ops kSerdataOps = {
    .eqkey = sd_eqkey,
    .get_size = sd_get_size,
    .from_ser = sd_from_ser,
    .from_ser_iov = sd_from_ser_iov,
    .from_keyhash = sd_from_keyhash,
    .from_sample = sd_from_sample,
    .to_ser = sd_to_ser,
    .to_ser_ref = sd_to_ser_ref,
    .to_ser_unref = sd_to_ser_unref,
    .to_sample = sd_to_sample,
    .to_untyped = sd_to_untyped,
    .untyped_to_sample = sd_untyped_to_sample,
    .free = sd_free,
    .print = sd_print,
    .get_keyhash = sd_get_keyhash,
    .get_sample_size = nullptr,
    .from_iox_buffer = nullptr,
};

void st_free(ddsi_sertype* t)
{
    ddsi_sertype_fini(t);
    delete static_cast<Sertype*>(t);
}
// PBI never hands Cyclone sample buffers (no loans, no dds_read into samples), so the
// sample-array operations have nothing to do.
void st_zero_samples(const ddsi_sertype*, void*, size_t) {}
void st_realloc_samples(void** ptrs, const ddsi_sertype*, void*, size_t, size_t count)
{
    for (size_t i = 0; i < count; ++i) {
        ptrs[i] = nullptr;
    }
}
void st_free_samples(const ddsi_sertype*, void**, size_t, dds_free_op_t) {}
bool st_equal(const ddsi_sertype* a, const ddsi_sertype* b) { return static_cast<const Sertype*>(a)->ops == static_cast<const Sertype*>(b)->ops; }
uint32_t st_hash(const ddsi_sertype* t)
{
    uint32_t h = 2166136261u;
    for (const char* c = ops_of(t).type_name; *c != '\0'; ++c) {
        h = (h ^ static_cast<unsigned char>(*c)) * 16777619u;
    }
    return h;
}
size_t st_serialized_size(const ddsi_sertype* t, const void* sample) { return encoded_size(ops_of(t), sample); }
bool st_serialize_into(const ddsi_sertype* t, const void* sample, void* dst, size_t size)
{
    return encode(ops_of(t), sample, static_cast<char*>(dst), size) != 0;
}

const ddsi_sertype_ops kSertypeOps = {
    .version = ddsi_sertype_v0,
    .arg = nullptr,
    .free = st_free,
    .zero_samples = st_zero_samples,
    .realloc_samples = st_realloc_samples,
    .free_samples = st_free_samples,
    .equal = st_equal,
    .hash = st_hash,
    .type_id = nullptr,
    .type_map = nullptr,
    .type_info = nullptr,
    .derive_sertype = nullptr,
    .get_serialized_size = st_serialized_size,
    .serialize_into = st_serialize_into,
};

ddsi_sertype* make_sertype(const TypeOps& ops)
{
    auto* t = new Sertype();
    // The keyhash goes out with every sample: Fast DDS readers need it to tell instances
    // apart when a dispose carries only the key.
    uint32_t flags = DDSI_SERTYPE_FLAG_REQUEST_KEYHASH;
    if (!ops.has_key) {
        flags |= DDSI_SERTYPE_FLAG_TOPICKIND_NO_KEY;
    }
    ddsi_sertype_init_flags(t, ops.type_name, &kSertypeOps, &kSerdataOps, flags);
    t->ops = &ops;
    t->allowed_data_representation = DDS_DATA_REPRESENTATION_FLAG_XCDR1;
    return t;
}

std::string guid_string(const dds_guid_t& g)
{
    char s[64];
    std::snprintf(s, sizeof s, "%02x%02x%02x%02x.%02x%02x%02x%02x.%02x%02x%02x%02x|%02x%02x%02x%02x", g.v[0], g.v[1],
                  g.v[2], g.v[3], g.v[4], g.v[5], g.v[6], g.v[7], g.v[8], g.v[9], g.v[10], g.v[11], g.v[12], g.v[13],
                  g.v[14], g.v[15]);
    return s;
}

std::string partition_of(const dds_qos_t* qos)
{
    uint32_t n = 0;
    char** ps = nullptr;
    std::string joined;
    if (qos != nullptr && dds_qget_partition(qos, &n, &ps)) {
        for (uint32_t i = 0; i < n; ++i) {
            if (!joined.empty()) {
                joined += ',';
            }
            joined += ps[i];
            dds_free(ps[i]);
        }
        dds_free(ps);
    }
    return joined;
}

dds_duration_t to_dds(Timeout t) { return static_cast<dds_duration_t>(t.count()); }

}  // namespace

// ---------------------------------------------------------------- participant

// This process's domain `id`, made by the first participant in it with CYCLONEDDS_URI (if
// set) and then what PBI needs: key hashes in outgoing data. Without them Cyclone sends a
// dispose with the key's bytes only, and Fast DDS, which looks for the hash, works one out
// from the wrong bytes, so a Fast DDS reader cannot tell which instance went (a deleted
// program). The last participant deletes it, as Cyclone does with a domain it makes by itself
// (left to the process's exit, it crashed there with the security plug-ins loaded).
class DomainUse {
public:
    explicit DomainUse(dds_domainid_t id) : id_(id)
    {
        std::lock_guard lock(mutex_);
        auto& [domain, users] = domains_[id_];
        if (users++ == 0) {
            const char* uri = std::getenv("CYCLONEDDS_URI");
            std::string config = uri != nullptr && *uri != 0 ? std::string(uri) + "," : std::string();
            config += "<CycloneDDS><Domain id=\"any\"><Internal><GenerateKeyhash>true</GenerateKeyhash></Internal>"
                      "</Domain></CycloneDDS>";
            domain = dds_create_domain(id_, config.c_str());  // a bad config shows when the participant is made
        }
    }
    ~DomainUse()
    {
        std::lock_guard lock(mutex_);
        auto it = domains_.find(id_);
        if (--it->second.second == 0) {
            if (it->second.first > 0) dds_delete(it->second.first);
            domains_.erase(it);
        }
    }
    DomainUse(const DomainUse&) = delete;
    DomainUse& operator=(const DomainUse&) = delete;

private:
    const dds_domainid_t id_;
    static inline std::mutex mutex_;
    static inline std::map<dds_domainid_t, std::pair<dds_entity_t, int>> domains_;  // guarded by mutex_
};

class Core {
public:
    explicit Core(const BusConfig& config) : domain_(static_cast<dds_domainid_t>(config.domain_id))
    {
        // CYCLONEDDS_URI, if set, configures the domain for everything PBI does not set.
        dds_qos_t* qos = dds_create_qos();
        dds_qset_entity_name(qos, config.participant_name.c_str());
        if (!config.user_data.empty()) {
            dds_qset_userdata(qos, config.user_data.data(), config.user_data.size());
        }
        participant_ = dds_create_participant(static_cast<dds_domainid_t>(config.domain_id), qos, nullptr);
        dds_delete_qos(qos);
        if (participant_ < 0) {
            throw ConfigError("Cyclone DDS refused to create a participant in domain " +
                              std::to_string(config.domain_id) + ": " + dds_strretcode(participant_));
        }
        dds_qos_t* group = dds_create_qos();
        if (!config.partition.empty()) {
            dds_qset_partition1(group, config.partition.c_str());
        }
        publisher_ = dds_create_publisher(participant_, group, nullptr);
        subscriber_ = dds_create_subscriber(participant_, group, nullptr);
        dds_delete_qos(group);
        if (publisher_ < 0 || subscriber_ < 0) {
            dds_delete(participant_);
            throw ConfigError("Cyclone DDS refused a publisher or subscriber for partition '" + config.partition + "'");
        }
        // The discovery graph, from the built-in topics.
        dds_listener_t* l = dds_create_listener(this);
        dds_lset_data_available(l, [](dds_entity_t r, void* self) { static_cast<Core*>(self)->on_discovery(r); });
        // The listener is attached once the reader ids are known: on_discovery tells the
        // three apart by id.
        participants_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
        publications_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
        subscriptions_reader_ = dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
        for (dds_entity_t r : {participants_reader_, publications_reader_, subscriptions_reader_}) {
            dds_set_listener(r, l);
        }
        dds_delete_listener(l);
        // What was known before the listeners were attached does not trigger them.
        for (dds_entity_t r : {participants_reader_, publications_reader_, subscriptions_reader_}) {
            on_discovery(r);
        }
    }

    ~Core()
    {
        board_.reset();  // its reader and writer go before the participant
        // Deleting the participant deletes every entity it contains.
        dds_delete(participant_);
    }

    // Readiness on both sides of a match (match_board.hpp), started on first use.
    MatchBoard& board();

    // The topic entity and the sertype Cyclone registered for it (samples written on the
    // topic must carry exactly that sertype).
    std::pair<dds_entity_t, const ddsi_sertype*> topic(const char* name, const TypeOps& ops)
    {
        std::lock_guard lock(mutex_);
        if (auto it = topics_.find(name); it != topics_.end()) {
            if (it->second.ops != &ops) {
                throw ConfigError(std::string("topic '") + name + "' is already used with type " +
                                  it->second.ops->type_name + ", not " + ops.type_name);
            }
            return {it->second.entity, it->second.sertype};
        }
        ddsi_sertype* st = make_sertype(ops);
        const dds_entity_t t = dds_create_topic_sertype(participant_, name, &st, nullptr, nullptr, nullptr);
        if (t < 0) {
            throw ConfigError(std::string("Cyclone DDS refused topic '") + name + "': " + dds_strretcode(t));
        }
        topics_.emplace(name, TopicEntry{t, &ops, st});
        return {t, st};
    }

    dds_entity_t participant() const { return participant_; }
    dds_entity_t publisher() const { return publisher_; }
    dds_entity_t subscriber() const { return subscriber_; }

    const DiscoveryGraph& graph() const { return graph_; }

private:
    void on_discovery(dds_entity_t reader)
    {
        void* samples[16] = {};
        dds_sample_info_t infos[16];
        const bool is_participant = reader == participants_reader_;
        int n = 0;
        while ((n = dds_take(reader, samples, infos, 16, 16)) > 0) {
            for (int i = 0; i < n; ++i) {
                // An invalid sample (an entity gone) still carries its key.
                const bool alive = infos[i].instance_state == DDS_IST_ALIVE && infos[i].valid_data;
                if (is_participant) {
                    const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
                    if (!alive) {
                        graph_.remove_participant(guid_string(p->key));
                        continue;
                    }
                    char* name = nullptr;
                    void* data = nullptr;
                    size_t size = 0;
                    const bool named = dds_qget_entity_name(p->qos, &name) && name != nullptr;
                    const bool has_data = dds_qget_userdata(p->qos, &data, &size) && data != nullptr;
                    if (named || has_data) {
                        graph_.set_participant(guid_string(p->key), named ? name : "",
                                               has_data ? std::string(static_cast<const char*>(data), size) : "");
                    }
                    dds_free(name);
                    dds_free(data);
                    continue;
                }
                const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
                const std::string guid = guid_string(e->key);
                if (!alive) {
                    graph_.remove_endpoint(guid);
                    continue;
                }
                const auto kind = reader == publications_reader_ ? EndpointInfo::Kind::kPublisher
                                                                 : EndpointInfo::Kind::kSubscriber;
                graph_.set_endpoint(guid, guid_string(e->participant_key),
                                    EndpointInfo{kind, e->topic_name ? e->topic_name : "",
                                                 e->type_name ? e->type_name : "", "", guid_hex(e->key.v),
                                                 partition_of(e->qos), ""});
            }
            dds_return_loan(reader, samples, n);
        }
    }

    struct TopicEntry {
        dds_entity_t entity;
        const TypeOps* ops;
        const ddsi_sertype* sertype;  // owned by Cyclone, alive as long as the topic
    };

    DomainUse domain_;  // first made, last gone: after the participant is deleted
    dds_entity_t participant_ = 0;
    dds_entity_t publisher_ = 0;
    dds_entity_t subscriber_ = 0;
    dds_entity_t participants_reader_ = 0;
    dds_entity_t publications_reader_ = 0;
    dds_entity_t subscriptions_reader_ = 0;
    std::mutex mutex_;
    std::map<std::string, TopicEntry> topics_;  // guarded by mutex_
    std::mutex board_mutex_;
    std::unique_ptr<MatchBoard> board_;  // guarded by board_mutex_ until made
    DiscoveryGraph graph_;                      // participants by GUID
};

namespace {

dds_qos_t* make_qos(Intent intent)
{
    const Qos q = qos_for(intent);
    dds_qos_t* qos = dds_create_qos();
    // A full reliable history makes a write wait for acknowledgements this long.
    dds_qset_reliability(qos, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_SECS(5));
    dds_qset_durability(qos, q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, q.keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, q.keep_all ? 1 : q.depth);
    dds_qset_resource_limits(qos, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                             q.keep_all ? DDS_LENGTH_UNLIMITED : q.depth);
    // A writer that goes away (a service restarting) must not delete its instances.
    dds_qset_writer_data_lifecycle(qos, false);
    const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
    dds_qset_data_representation(qos, 1, &xcdr1);
    return qos;
}

std::string guid_of(dds_entity_t entity)
{
    dds_guid_t g;
    if (dds_get_guid(entity, &g) != DDS_RETCODE_OK) {
        return {};
    }
    return guid_hex(g.v);
}

// The GUIDs of the endpoints matched with `entity` (a writer's readers or a reader's
// writers), from Cyclone's matched-endpoint data. Not for a listener: it locks the entity.
std::vector<std::string> matched_guids(dds_entity_t entity, bool writer)
{
    std::vector<dds_instance_handle_t> handles(16);
    for (;;) {
        const dds_return_t n = writer ? dds_get_matched_subscriptions(entity, handles.data(), handles.size())
                                      : dds_get_matched_publications(entity, handles.data(), handles.size());
        if (n < 0) {
            return {};
        }
        if (static_cast<std::size_t>(n) <= handles.size()) {
            handles.resize(static_cast<std::size_t>(n));
            break;
        }
        handles.resize(static_cast<std::size_t>(n));
    }
    std::vector<std::string> guids;
    for (const dds_instance_handle_t h : handles) {
        dds_builtintopic_endpoint_t* ep = writer ? dds_get_matched_subscription_data(entity, h)
                                                 : dds_get_matched_publication_data(entity, h);
        if (ep != nullptr) {
            guids.push_back(guid_hex(ep->key.v));
            dds_builtintopic_free_endpoint(ep);
        }
    }
    return guids;
}

SampleInfo to_info(const dds_sample_info_t& si)
{
    char writer[32];
    std::snprintf(writer, sizeof writer, "%016llx", static_cast<unsigned long long>(si.publication_handle));
    return SampleInfo{si.source_timestamp, si.valid_data, writer};
}

class CycloneWriter final : public Writer {
public:
    // `board`: whether wait_for_matched waits for the readers to announce this writer.
    CycloneWriter(std::shared_ptr<Core> core, const char* topic, Intent intent, const TypeOps& ops, bool board)
        : core_(std::move(core)), ops_(ops), topic_(topic),
          local_(board ? core_->board().add([this] { return matched_guids(writer_, true); }) : nullptr)
    {
        const auto [t, sertype] = core_->topic(topic, ops);
        sertype_ = sertype;
        dds_qos_t* qos = make_qos(intent);
        dds_listener_t* l = dds_create_listener(this);
        dds_lset_publication_matched(l, [](dds_entity_t, const dds_publication_matched_status_t st, void* self) {
            auto* w = static_cast<CycloneWriter*>(self);
            w->matched_.set(st.current_count);
            if (w->local_) {
                w->core_->board().changed(w->local_);
            }
        });
        writer_ = dds_create_writer(core_->publisher(), t, qos, l);
        dds_delete_listener(l);
        dds_delete_qos(qos);
        if (writer_ < 0) {
            throw ConfigError(std::string("Cyclone DDS refused a writer on '") + topic + "': " + dds_strretcode(writer_));
        }
        if (local_) {
            core_->board().set_guid(local_, guid_of(writer_));
        }
    }
    ~CycloneWriter() override
    {
        if (local_) {
            core_->board().remove(local_);
        }
        dds_set_listener(writer_, nullptr);
        dds_delete(writer_);
    }

    Status write(const void* sample) override
    {
        ddsi_serdata* sd = sd_from_sample(sertype_, SDK_DATA, sample);
        if (sd == nullptr) {
            return base::Error(std::string("write of ") + ops_.type_name + " on '" + topic_ + "' failed: cannot serialize");
        }
        sd->timestamp.v = dds_time();
        const dds_return_t rc = dds_writecdr(writer_, sd);
        if (rc == DDS_RETCODE_OK) {
            return {};
        }
        return base::Error(std::string("write of ") + ops_.type_name + " on '" + topic_ + "' failed: " + dds_strretcode(rc));
    }

    Status dispose(const void* sample) override
    {
        const dds_return_t rc = dds_dispose(writer_, sample);
        if (rc == DDS_RETCODE_OK) {
            return {};
        }
        return base::Error("dispose on '" + topic_ + "' failed: " + dds_strretcode(rc));
    }

    std::size_t matched() const override { return matched_.get(); }
    std::string guid() const override { return guid_of(writer_); }
    bool wait_for_matched(std::size_t count, Timeout timeout) const override
    {
        return local_ ? core_->board().wait_confirmed(local_, count, timeout) : matched_.wait_for(count, timeout);
    }
    bool wait_for_acknowledgments(Timeout timeout) override { return dds_wait_for_acks(writer_, to_dds(timeout)) == DDS_RETCODE_OK; }

private:
    const std::shared_ptr<Core> core_;
    const TypeOps& ops_;
    const std::string topic_;
    const ddsi_sertype* sertype_ = nullptr;
    dds_entity_t writer_ = 0;
    MatchCounter matched_;
    const std::shared_ptr<MatchBoard::Local> local_;
};

class CycloneReader final : public Reader {
public:
    // `board`: whether wait_for_matched waits for the writers to announce this reader.
    CycloneReader(std::shared_ptr<Core> core, const char* topic, Intent intent, const TypeOps& ops,
                  SampleHandler handler, bool board)
        : core_(std::move(core)), ops_(ops), topic_(topic), handler_(std::move(handler)), scratch_(ops.create()),
          local_(board ? core_->board().add([this] { return matched_guids(reader_, false); }) : nullptr)
    {
        const dds_entity_t t = core_->topic(topic, ops).first;
        dds_qos_t* qos = make_qos(intent);
        if (const Qos q = qos_for(intent); q.keep_all && q.reader_backlog > 0) {
            dds_qset_resource_limits(qos, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, q.reader_backlog);
        }
        dds_listener_t* l = dds_create_listener(this);
        dds_lset_subscription_matched(l, [](dds_entity_t, const dds_subscription_matched_status_t st, void* self) {
            auto* r = static_cast<CycloneReader*>(self);
            r->matched_.set(st.current_count);
            if (r->local_) {
                r->core_->board().changed(r->local_);
            }
        });
        dds_lset_data_available(l, [](dds_entity_t r, void* self) { static_cast<CycloneReader*>(self)->on_data(r); });
        reader_ = dds_create_reader(core_->subscriber(), t, qos, l);
        dds_delete_listener(l);
        dds_delete_qos(qos);
        if (reader_ < 0) {
            ops_.destroy(scratch_);
            throw ConfigError(std::string("Cyclone DDS refused a reader on '") + topic + "': " + dds_strretcode(reader_));
        }
        if (local_) {
            core_->board().set_guid(local_, guid_of(reader_));
        }
    }
    ~CycloneReader() override
    {
        if (local_) {
            core_->board().remove(local_);
        }
        // Removing the listener waits for a callback in flight to return.
        dds_set_listener(reader_, nullptr);
        dds_delete(reader_);
        ops_.destroy(scratch_);
    }

    bool take(void* sample, SampleInfo& info) override { return take_from(reader_, sample, info); }

    bool wait_for_data(Timeout timeout) override
    {
        std::unique_lock lock(data_mutex_);
        const uint64_t seen = arrivals_;
        return data_arrived_.wait_for(lock, timeout, [&] { return arrivals_ != seen; });
    }

    std::size_t matched() const override { return matched_.get(); }
    std::string guid() const override { return guid_of(reader_); }
    bool wait_for_matched(std::size_t count, Timeout timeout) const override
    {
        return local_ ? core_->board().wait_confirmed(local_, count, timeout) : matched_.wait_for(count, timeout);
    }

private:
    bool take_from(dds_entity_t reader, void* sample, SampleInfo& info)
    {
        ddsi_serdata* sd = nullptr;
        dds_sample_info_t si;
        while (dds_takecdr(reader, &sd, 1, &si, DDS_ANY_STATE) == 1) {
            bool ok = true;
            if (si.valid_data) {
                ok = sd_to_sample(sd, sample, nullptr, nullptr);
            } else {
                // A disposal comes as its instance's untyped key: a default sample with its key fields.
                const OwnedSample fresh(ops_);
                ops_.assign(sample, fresh.data);
                ok = key_fields_to_sample(ops_, sd, sample);
            }
            ddsi_serdata_unref(sd);
            // Invalid samples report disposals; a writer going away (no writers) is not one.
            if (ok && (si.valid_data || si.instance_state == DDS_IST_NOT_ALIVE_DISPOSED)) {
                info = to_info(si);
                return true;
            }
        }
        return false;
    }

    void on_data(dds_entity_t reader)
    {
        if (handler_) {
            SampleInfo info;
            while (take_from(reader, scratch_, info)) {
                try {
                    handler_(scratch_, info);
                } catch (const std::exception& e) {
                    std::fprintf(stderr, "pbi-bus: handler for '%s' threw: %s\n", topic_.c_str(), e.what());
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

    const std::shared_ptr<Core> core_;
    const TypeOps& ops_;
    const std::string topic_;
    const SampleHandler handler_;
    void* const scratch_;  // the sample push mode hands to the handler
    dds_entity_t reader_ = 0;
    MatchCounter matched_;
    const std::shared_ptr<MatchBoard::Local> local_;
    std::mutex data_mutex_;
    std::condition_variable data_arrived_;
    uint64_t arrivals_ = 0;  // guarded by data_mutex_
};

}  // namespace

MatchBoard& Core::board()
{
    std::lock_guard lock(board_mutex_);
    if (!board_) {
        board_ = make_match_board<CycloneWriter, CycloneReader>(this);
    }
    return *board_;
}

std::shared_ptr<Core> make_core(const BusConfig& config) { return std::make_shared<Core>(config); }

std::unique_ptr<Writer> make_writer(const std::shared_ptr<Core>& core, const char* topic, Intent intent,
                                    const TypeOps& ops)
{
    return std::make_unique<CycloneWriter>(core, topic, intent, ops, proves_matches(intent));
}

std::unique_ptr<Reader> make_reader(const std::shared_ptr<Core>& core, const char* topic, Intent intent,
                                    const TypeOps& ops, SampleHandler handler)
{
    return std::make_unique<CycloneReader>(core, topic, intent, ops, std::move(handler), proves_matches(intent));
}

std::vector<EndpointInfo> endpoints(const Core& core) { return core.graph().endpoints(); }

bool wait_for_endpoints(const Core& core, const std::function<bool(const std::vector<EndpointInfo>&)>& pred,
                        Timeout timeout)
{
    return core.graph().wait_for(pred, timeout);
}

const char* vendor_name() { return "cyclonedds"; }

std::string participant_guid(const Core& core) { return guid_of(core.participant()); }

}  // namespace pbi::bus::detail
