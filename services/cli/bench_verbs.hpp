// `pbi bench [NAME]`: runs the benchmark executables of a built tree (build/bin/pbi-bench-*)
// and collects their `BENCH <name> <value> <unit>` lines.
#pragma once

#include <CLI/CLI.hpp>

namespace pbi::cli {

void add_bench_verbs(CLI::App& pbi, int& exit_code);

}  // namespace pbi::cli
