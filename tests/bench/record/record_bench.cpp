// pbi-bench-record [--quick]: throughput of recording (push into the Recorder, zstd chunks
// written by its thread, file closed) and of replay (Reader + Replayer as fast as possible
// into a sink that decodes every sample) for glove-sized samples (GloveSample, 60 Hz
// stream) and map-sized ones (GridMap 200 x 200 cells). The bus is not in the loop: this
// is the disk side that must keep up with it.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "bus/type_support.hpp"
#include "cdr_bytes.hpp"
#include "record/recorder.hpp"
#include "record/replayer.hpp"
#include "record/schema.hpp"

namespace {

using namespace pbi;
using Clock = std::chrono::steady_clock;

struct DecodingSink final : public record::ReplaySink {
    explicit DecodingSink(const bus::TypeOps& o) : ops(o), sample(o.create()) {}
    ~DecodingSink() override { ops.destroy(sample); }
    record::Status prepare(const record::Channel&, const record::Schema&) override { return {}; }
    record::Status publish(const record::Channel&, const record::Message& m) override
    {
        if (!bus::decode(ops, sample, reinterpret_cast<const char*>(m.data.data()), m.data.size())) {
            return base::Error("decode");
        }
        bytes += m.data.size();
        return {};
    }
    const bus::TypeOps& ops;
    void* sample;
    uint64_t bytes = 0;
};

void run(const std::string& name, const bus::TypeOps& ops, const std::vector<std::vector<std::byte>>& samples,
         std::size_t count, const std::string& dir)
{
    const std::string path = dir + "/" + name + ".mcap";
    record::RecorderOptions o;
    o.output = path;
    o.queue_bytes = std::size_t{2} << 30;
    record::Status st;
    const auto t0 = Clock::now();
    auto rec = record::Recorder::start(o, record::pbi_idl_text(), st);
    const auto topic = rec->add_topic({"pbi/" + name, ops.type_name, "sensor"});
    uint64_t bytes = 0;
    for (std::size_t i = 0; i < count; ++i) {
        auto d = samples[i % samples.size()];
        bytes += d.size();
        rec->push(topic, 1'000'000'000ULL + i * 1000, i, std::move(d));
    }
    st = rec->stop();
    const double rec_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const auto c = rec->counters();
    if (!st || c.dropped != 0) {
        std::fprintf(stderr, "pbi-bench-record: %s: %s, %llu dropped\n", name.c_str(), st.error().message().c_str(),
                     static_cast<unsigned long long>(c.dropped));
    }
    const auto file_size = std::filesystem::file_size(path);

    const auto t1 = Clock::now();
    auto reader = record::Reader::open(path, st);
    DecodingSink sink(ops);
    record::SteadyReplayClock clock;
    record::ReplayOptions ro;
    ro.rate = 0;
    record::Replayer rep(*reader, ro, sink, clock);
    st = rep.run();
    const double rep_s = std::chrono::duration<double>(Clock::now() - t1).count();
    if (!st || rep.counters().published != count) {
        std::fprintf(stderr, "pbi-bench-record: %s replay: %s, %llu of %zu\n", name.c_str(), st.error().message().c_str(),
                     static_cast<unsigned long long>(rep.counters().published), count);
    }
    std::printf("# %s: %zu samples of %zu B, file %.1f MB (zstd), record %.3f s, replay %.3f s\n", name.c_str(),
                count, samples[0].size(), static_cast<double>(file_size) / 1e6, rec_s, rep_s);
    std::printf("BENCH record_%s_samples %.0f samples/s\n", name.c_str(), static_cast<double>(count) / rec_s);
    std::printf("BENCH record_%s_bytes %.1f MB/s\n", name.c_str(), static_cast<double>(bytes) / 1e6 / rec_s);
    std::printf("BENCH replay_%s_samples %.0f samples/s\n", name.c_str(), static_cast<double>(count) / rep_s);
    std::printf("BENCH replay_%s_bytes %.1f MB/s\n", name.c_str(), static_cast<double>(sink.bytes) / 1e6 / rep_s);
    std::filesystem::remove(path);
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app("pbi-bench-record: MCAP record and replay throughput", "pbi-bench-record");
    bool quick = false;
    app.add_flag("--quick", quick, "A few seconds instead of the full run");
    CLI11_PARSE(app, argc, argv);
    const std::string dir = std::filesystem::temp_directory_path() / ("pbi-bench-record-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);

    std::mt19937 rng(12);
    std::uniform_real_distribution<double> angle(-1.5, 1.5);
    std::vector<std::vector<std::byte>> gloves;
    for (uint32_t i = 0; i < 64; ++i) {
        msg::GloveSample g;
        g.seq(i);
        g.stamp(1'700'000'000'000'000'000LL + i * 16'666'667LL);
        for (auto& a : g.joint_angles()) {
            a = angle(rng);
        }
        gloves.push_back(testing::cdr_bytes(g));
    }
    std::vector<std::vector<std::byte>> maps;
    std::uniform_real_distribution<float> p(0.0F, 1.0F);
    for (uint32_t i = 0; i < 4; ++i) {
        msg::GridMap m;
        m.robot_id("yellow");
        m.width(200);
        m.height(200);
        m.resolution(0.05);
        std::vector<float> occ(200 * 200, 0.5F);
        for (std::size_t k = 0; k < occ.size(); k += 7) {
            occ[k] = p(rng);  // partly explored: compressible, not trivially
        }
        m.occupancy(occ);
        maps.push_back(testing::cdr_bytes(m));
    }
    run("glove", bus::type_ops<msg::GloveSample>(), gloves, quick ? 100'000 : 2'000'000, dir);
    run("map", bus::type_ops<msg::GridMap>(), maps, quick ? 200 : 3'000, dir);
    std::filesystem::remove_all(dir);
    return 0;
}
