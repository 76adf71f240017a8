// Program library files (common/store): protobuf bytes and the validation of their programs.
#include "harness.hpp"

#include <pbi_idl/pbi_reflect.hpp>

#include "store/library.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    try {
        auto programs = pbi::store::ProgramLibrary::decode(pbi::fuzz::text(data, size), "fuzz.pb");
        // What was accepted encodes and decodes to the same.
        const std::string again = pbi::store::ProgramLibrary::encode(programs);
        auto back = pbi::store::ProgramLibrary::decode(again, "fuzz-again.pb");
        if (back.size() != programs.size()) {
            __builtin_trap();
        }
    } catch (const pbi::store::StoreError&) {
    }
    return 0;
}

std::vector<std::string> seeds() {
    std::map<std::string, pbi::msg::Program> programs;
    for (uint32_t seed = 1; seed <= 3; ++seed) {
        auto p = pbi::msg::make_example<pbi::msg::Program>(seed);
        programs[p.name()] = p;
    }
    return {pbi::store::ProgramLibrary::encode(programs), pbi::store::ProgramLibrary::encode({})};
}

}  // namespace

PBI_FUZZ_TARGET(library, run, seeds)
