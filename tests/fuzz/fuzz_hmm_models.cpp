// Gesture model files (common/hmm/io.hpp): protobuf and our validation, and MLLR transforms.
#include "harness.hpp"

#include "hmm/io.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    if (size == 0) {
        return 0;
    }
    const std::string bytes = pbi::fuzz::text(data + 1, size - 1);
    if (data[0] & 1) {
        auto t = pbi::hmm::parse_transform(bytes, "fuzz.mllr");
        (void)t;
    } else {
        auto m = pbi::hmm::parse_models(bytes, "fuzz.hmm");
        if (m.ok()) {
            // A parsed model set serialises and parses again.
            auto again = pbi::hmm::parse_models(pbi::hmm::serialize_models(m.value()), "fuzz-again.hmm");
            if (!again.ok()) {
                __builtin_trap();
            }
        }
    }
    return 0;
}

std::vector<std::string> seeds() { return {pbi::fuzz::prefixed(0, pbi::fuzz::repo_file("deploy/models/gesture.hmm"))}; }

}  // namespace

PBI_FUZZ_TARGET(hmm_models, run, seeds)
