// CDR payloads of every topic (common/bus type support, what a sample on the wire or in
// a recording decodes through): the first byte picks the topic, the rest is the payload.
#include "harness.hpp"

#include <pbi_idl/pbi_reflect.hpp>

#include "bus/topics.hpp"
#include "bus/type_support.hpp"
#include "record/bus_bridge.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    const auto& topics = pbi::record::bus_topics();
    if (size == 0 || topics.empty()) {
        return 0;
    }
    const auto& topic = topics[data[0] % topics.size()];
    pbi::bus::OwnedSample sample(*topic.ops);
    if (pbi::bus::decode(*topic.ops, sample.data, reinterpret_cast<const char*>(data + 1), size - 1)) {
        // What decoded encodes again.
        std::vector<char> buf(pbi::bus::encoded_size(*topic.ops, sample.data));
        if (pbi::bus::encode(*topic.ops, sample.data, buf.data(), buf.size()) == 0) {
            __builtin_trap();
        }
    }
    return 0;
}

std::vector<std::string> seeds() {
    std::vector<std::string> out;
    const auto& topics = pbi::record::bus_topics();
    for (std::size_t i = 0; i < topics.size(); ++i) {
        pbi::bus::OwnedSample sample(*topics[i].ops);
        std::vector<char> buf(pbi::bus::encoded_size(*topics[i].ops, sample.data));
        const std::size_t n = pbi::bus::encode(*topics[i].ops, sample.data, buf.data(), buf.size());
        out.push_back(pbi::fuzz::prefixed(static_cast<int>(i), std::string(buf.data(), n)));
    }
    // Examples with every field set, for the types whose example is cheap to name.
    auto add = [&](const char* name, const auto& v) {
        for (std::size_t i = 0; i < topics.size(); ++i) {
            if (topics[i].name == name) {
                std::vector<char> buf(pbi::bus::encoded_size(*topics[i].ops, &v));
                const std::size_t n = pbi::bus::encode(*topics[i].ops, &v, buf.data(), buf.size());
                out.push_back(pbi::fuzz::prefixed(static_cast<int>(i), std::string(buf.data(), n)));
            }
        }
    };
    add(pbi::bus::topics::kTaskRequest.name, pbi::msg::make_example<pbi::msg::TaskRequest>(1));
    add(pbi::bus::topics::kRobotState.name, pbi::msg::make_example<pbi::msg::RobotState>(2));
    add(pbi::bus::topics::kGlove.name, pbi::msg::make_example<pbi::msg::GloveSample>(3));
    add(pbi::bus::topics::kSpeech.name, pbi::msg::make_example<pbi::msg::SpeechEvent>(4));
    add(pbi::bus::topics::kProgramLibrary.name, pbi::msg::make_example<pbi::msg::Program>(5));
    return out;
}

}  // namespace

PBI_FUZZ_TARGET(cdr, run, seeds)
