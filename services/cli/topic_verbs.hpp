// `pbi topic list | echo | pub`: look at and poke the bus from a shell.
#pragma once

#include <CLI/CLI.hpp>

#include "bus/config.hpp"

namespace pbi::cli {

// Adds the `topic` subcommand; its verbs run when the app is parsed and return their
// exit code through `exit_code`: 0 success, 1 runtime failure, 2 bad input.
void add_topic_verbs(CLI::App& pbi, bus::BusConfig& config, int& exit_code);

}  // namespace pbi::cli
