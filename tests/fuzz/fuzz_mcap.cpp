// MCAP recordings (common/record): the reader (summary, chunk indexes, a scan of a damaged
// file, zstd/lz4 chunks, CRCs) and the CDR of every message, decoded as replay does.
#include "harness.hpp"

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

std::vector<std::string> seeds() {
    return {pbi::fuzz::repo_file("tests/fixtures/interpret/input.mcap"),
            pbi::fuzz::repo_file("tests/fixtures/arbiter/input.mcap")};
}

}  // namespace

PBI_FUZZ_TARGET(mcap, run, seeds)
