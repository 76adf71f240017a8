// `pbi program list | show | delete | rename`: the program library. list and show read
// pbi/program/library (state QoS: every stored program arrives) or, with --file, the
// library file itself (common/store); delete and rename send a ProgramCommand to
// pbi-interpret, the library's one writer, and wait for its answer and for the library
// topic to change.
#pragma once

#include <CLI/CLI.hpp>

#include "bus/config.hpp"

namespace pbi::cli {

// Exit codes through `exit_code`: 0 success, 1 runtime failure (no pbi-interpret, no
// answer, the command refused: the message names the program), 2 bad input.
void add_program_verbs(CLI::App& pbi, bus::BusConfig& config, int& exit_code);

}  // namespace pbi::cli
