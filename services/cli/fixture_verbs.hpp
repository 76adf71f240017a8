// `pbi fixture run DIR` and `pbi fixture rerecord DIR`: recorded-topic integration tests.
// A fixture folder (tests/fixtures/<name>/) holds fixture.yaml, the recorded input
// (input.mcap) and the output expected from the service (expected.jsonl). The harness
// starts the service in its own process and DDS partition, replays the input into it,
// collects what it publishes on the output topics and compares that with expected.jsonl
// (record/compare.hpp); `rerecord` writes expected.jsonl instead, after an intended change.
#pragma once

#include <CLI/CLI.hpp>

namespace pbi::cli {

// Exit codes through `exit_code`: 0 match (or rerecorded), 1 differences or the service
// failed, 2 a bad fixture (one line naming the file, line and key).
void add_fixture_verbs(CLI::App& pbi, int& exit_code);

}  // namespace pbi::cli
