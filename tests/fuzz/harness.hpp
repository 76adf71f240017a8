// One fuzz harness per parser of outside data. Each harness file defines
//   int run(const std::uint8_t* data, std::size_t size)      // one input, returns 0
//   std::vector<std::string> seeds()                          // inputs made by our writers
// and ends with PBI_FUZZ_TARGET(name, run, seeds). Built with PBI_FUZZ_MAIN (the
// libFuzzer executables pbi-fuzz-<name>, -DPBI_FUZZ=ON) the macro is libFuzzer's entry
// point; otherwise it registers the harness for fuzz_regression_test, which replays the
// seeds and every file in tests/fuzz/regressions/<name>/ through it.
//
// A harness catches only the error a parser documents (SemanticsError, StoreError,
// an Expected's error, ...); anything else escaping is a finding, like a sanitizer report.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pbi::fuzz {

using RunFn = int (*)(const std::uint8_t*, std::size_t);
using SeedsFn = std::vector<std::string> (*)();

struct Harness {
    const char* name;
    RunFn run;
    SeedsFn seeds;
};

std::vector<Harness>& registry();

struct Register {
    Register(const char* name, RunFn run, SeedsFn seeds) { registry().push_back({name, run, seeds}); }
};

// Writes the input to this process's scratch file (one per harness and process, in
// $TMPDIR or /tmp) and returns its path, for parsers that read a file.
std::string scratch_file(const char* harness, const std::uint8_t* data, std::size_t size);

// Logging of the libraries off (spdlog), and with PBI_FUZZ_WRITE_SEEDS=<dir> the seeds
// written to <dir> (run.sh does this to build a corpus), then exit.
int initialize(const char* name, SeedsFn seeds);

// A selector byte followed by `rest` (appended: GCC 12 warns on char + string temporaries).
inline std::string prefixed(int selector, const std::string& rest) {
    std::string s(1, static_cast<char>(selector));
    s += rest;
    return s;
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace pbi::fuzz

#ifdef PBI_FUZZ_MAIN
#define PBI_FUZZ_TARGET(name, run_fn, seeds_fn)                                                             \
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return run_fn(data, size); } \
    extern "C" int LLVMFuzzerInitialize(int*, char***) { return pbi::fuzz::initialize(#name, seeds_fn); }
#else
#define PBI_FUZZ_TARGET(name, run_fn, seeds_fn) \
    static const pbi::fuzz::Register pbi_fuzz_register_##name(#name, run_fn, seeds_fn);
#endif

namespace pbi::fuzz {
// The text of a file of the repository (PBI_SOURCE_DIR/relative); empty when absent.
std::string repo_file(const std::string& relative);
}  // namespace pbi::fuzz
