// The semantics database (common/interpretation): the XML users edit.
#include "harness.hpp"

#include "interpretation/semantics.hpp"

namespace {

int run(const std::uint8_t* data, std::size_t size) {
    using pbi::interpretation::Semantics;
    try {
        const Semantics s = Semantics::parse(pbi::fuzz::text(data, size), "fuzz.xml");
        // What is accepted is what the file says: priorities as written (none wrapped
        // round an int), point indexes 0..15.
        for (const auto& r : s.rules()) {
            if (s.find(r.name) == nullptr || r.priority < -1000000 || r.priority > 1000000) {
                __builtin_trap();
            }
            for (const auto& call : r.calls) {
                for (const auto& p : call.params) {
                    if (p.index < 0 || p.index > 15) {
                        __builtin_trap();
                    }
                }
            }
        }
        for (const char* level : {"high", "medium", "low"}) {
            try {
                (void)s.priority(level);
            } catch (const pbi::interpretation::SemanticsError&) {
            }
        }
    } catch (const pbi::interpretation::SemanticsError&) {
    }
    return 0;
}

std::vector<std::string> seeds() { return {pbi::fuzz::repo_file("deploy/semantics.xml")}; }

}  // namespace

PBI_FUZZ_TARGET(semantics, run, seeds)
