// MCAP recordings (common/record): the reader (summary, chunk indexes, a scan of a damaged
// file, zstd/lz4 chunks, CRCs) and the CDR of every message, decoded as replay does.
#include "harness.hpp"

#include <fstream>
#include <iterator>

#include "bus/topics.hpp"
#include "bus/type_support.hpp"
#include "record/bus_bridge.hpp"
#include "record/mcap.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    const std::string path = pbi::fuzz::scratch_file("mcap", data, size);
    pbi::record::Status status;
    auto reader = pbi::record::Reader::open(path, status);
    if (!reader) {
        return 0;
    }
    const auto& channels = reader->summary().channels;
    (void)reader->for_each_message([&](const pbi::record::Message& m) {
        const auto c = channels.find(m.channel_id);
        if (c == channels.end()) {
            return true;
        }
        if (const auto* topic = pbi::record::find_bus_topic(c->second.topic)) {
            pbi::bus::OwnedSample sample(*topic->ops);
            (void)pbi::bus::decode(*topic->ops, sample.data, reinterpret_cast<const char*>(m.data.data()), m.data.size());
        }
        return true;
    });
    return 0;
}

// A small recording by our writer: two PBI topics, a few messages in two chunks.
std::string small_recording(pbi::record::Compression compression, bool close) {
    namespace r = pbi::record;
    const std::string path = pbi::fuzz::scratch_file("mcap_seed", nullptr, 0);
    r::Status st;
    r::WriterOptions o;
    o.compression = compression;
    o.chunk_size = 600;
    auto w = r::Writer::open(path, o, st);
    if (!w) return {};
    for (const auto* topic : {pbi::record::find_bus_topic(pbi::bus::topics::kTaskRequest.name),
                              pbi::record::find_bus_topic(pbi::bus::topics::kRobotState.name)}) {
        if (topic == nullptr) continue;
        const uint16_t schema = w->add_schema(topic->ops->type_name, "omgidl", "struct X {};");
        const uint16_t channel = w->add_channel(schema, topic->name, "cdr", {});
        pbi::bus::OwnedSample sample(*topic->ops);
        std::vector<char> buf(pbi::bus::encoded_size(*topic->ops, sample.data));
        const std::size_t n = pbi::bus::encode(*topic->ops, sample.data, buf.data(), buf.size());
        for (uint32_t i = 0; i < 4; ++i) {
            (void)w->write(channel, i, 1000 + i, 1000 + i, buf.data(), n);
        }
    }
    (void)w->write_metadata("pbi", {{"k", "v"}});
    if (close) (void)w->close();
    else (void)w->flush();
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> seeds() {
    using pbi::record::Compression;
    // Small files of our writer (fast to mutate), and one real recording.
    return {small_recording(Compression::kNone, true), small_recording(Compression::kZstd, true),
            small_recording(Compression::kLz4, true), small_recording(Compression::kZstd, false),
            pbi::fuzz::repo_file("tests/fixtures/interpret/input.mcap")};
}

}  // namespace

PBI_FUZZ_TARGET(mcap, run, seeds)
