// Glove samples (common/hand, common/glove): the first byte picks the form. 0: the serial
// device's byte stream (FrameParser), 1: a recording (one GloveSample as JSON per line,
// RecordingReader), 2: a sample as JSON through from_msg and the SampleValidator, 3: a
// simulated user's script step.
#include "harness.hpp"

#include <pbi_idl/json_support.hpp>
#include <pbi_idl/pbi_reflect.hpp>

#include "glove/recording.hpp"
#include "glove/serial.hpp"
#include "hand/msg.hpp"
#include "hand/sample.hpp"
#include "hand/script.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        return 0;
    }
    const std::uint8_t* p = data + 1;
    const std::size_t n = size - 1;
    switch (data[0] % 4) {
        case 0: {
            pbi::glove::FrameParser parser;
            // In two pieces, as a serial line delivers them.
            const std::size_t half = n / 2;
            auto a = parser.push(p, half);
            auto b = parser.push(p + half, n - half);
            pbi::hand::SampleValidator v;
            for (const auto& s : a) (void)v.check(s, s.stamp_ns);
            for (const auto& s : b) (void)v.check(s, s.stamp_ns);
            break;
        }
        case 1: {
            auto reader = pbi::glove::RecordingReader::open(pbi::fuzz::scratch_file("glove", p, n));
            if (reader.ok()) {
                for (int i = 0; i < 10000; ++i) {
                    auto next = reader.value().next();
                    if (!next.ok() || !next.value()) break;
                }
            }
            break;
        }
        case 2: {
            const auto j = nlohmann::ordered_json::parse(p, p + n, nullptr, false);
            if (j.is_discarded()) break;
            pbi::msg::GloveSample m;
            try {
                pbi::msg::from_json(j, m, "");
            } catch (const pbi::json_support::FieldError&) {
                break;
            }
            auto s = pbi::hand::from_msg(m);
            if (s.ok()) {
                pbi::hand::SampleValidator v;
                (void)v.check(s.value(), s.value().stamp_ns);
            }
            break;
        }
        default: {
            auto step = pbi::hand::parse_step(pbi::fuzz::text(p, n));
            (void)step;
            break;
        }
    }
    return 0;
}

std::vector<std::string> seeds() {
    std::vector<std::string> out;
    pbi::hand::HandSample s;
    s.user_id = "fuzz";
    s.stamp_ns = 1'700'000'000'000'000'000;
    s.seq = 3;
    const auto frame = pbi::glove::encode_frame(s);
    out.push_back(pbi::fuzz::prefixed(0, std::string(frame.begin(), frame.end()) + std::string(frame.begin(), frame.end())));
    const std::string line = pbi::msg::to_json(pbi::hand::to_msg(s)).dump();
    out.push_back(pbi::fuzz::prefixed(1, line + "\n" + line + "\n"));
    out.push_back(pbi::fuzz::prefixed(2, line));
    for (const char* step : {"right PTI at 2.0 1.5 hold 1.0", "right WVF for 2.0", "both PTI at 1 1 and 3 2 hold 1",
                             "both GPW hold 1", "pause 1.5", "garbage 2", "left WVB cycles 3"}) {
        out.push_back(pbi::fuzz::prefixed(3, step));
    }
    return out;
}

}  // namespace

PBI_FUZZ_TARGET(glove, run, seeds)
