// Program model files (common/intention/store.hpp): protobuf and our validation.
#include "harness.hpp"

#include <fstream>
#include <iterator>

#include <pbi_idl/parameters.hpp>

#include "intention/simulate.hpp"
#include "intention/store.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    const std::string path = pbi::fuzz::scratch_file("intention_models", data, size);
    auto loaded = pbi::intention::load_models(path);
    (void)loaded;
    return 0;
}

std::vector<std::string> seeds() {
    using namespace pbi::intention;
    Execution e;
    for (int t = 0; t <= 20; ++t) {
        e.poses.push_back({0.2 * t, 0.1 * t, 0.05 * t * t / 20, 0.1 * t});
    }
    e.actions = {{0.2, 2.0}, {2.2, 3.8}};
    std::vector<pbi::msg::PrimitiveCall> calls = {
        goto_call(2, 0.2), pbi::msg::primitive_call("Vacuum", {pbi::msg::word_parameter("state", "on")})};
    auto model = ProgramModel::build("one", calls, {e, e});
    if (!model.ok()) {
        return {};
    }
    const std::string path = pbi::fuzz::scratch_file("intention_models_seed", nullptr, 0);
    if (!save_models(path, {&model.value()}).ok()) {
        return {};
    }
    std::ifstream in(path, std::ios::binary);
    return {std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())};
}

}  // namespace

PBI_FUZZ_TARGET(intention_models, run, seeds)
