// `pbi record`, `pbi record info` and `pbi replay`: MCAP recordings of the bus
// (common/record), the schema the IDL text and the messages the CDR bytes as they travelled.
#pragma once

#include <CLI/CLI.hpp>

#include "bus/config.hpp"

namespace pbi::cli {

// Adds `record` (with `record info`) and `replay`; exit codes through `exit_code`:
// 0 success, 1 runtime failure or a damaged recording (what was intact was used),
// 2 bad input (unknown topic, bad regex, not an MCAP file).
void add_record_verbs(CLI::App& pbi, bus::BusConfig& config, int& exit_code);

}  // namespace pbi::cli
