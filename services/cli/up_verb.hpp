// `pbi up LAUNCHFILE`: starts the services a launch file lists (build/bin executables
// with their arguments), keeps them running until Ctrl-C or until one of them fails,
// then stops them all with SIGTERM. The main job is `pbi up deploy/embedded.launch`.
#pragma once

#include <CLI/CLI.hpp>

namespace pbi::cli {

void add_up_verb(CLI::App& pbi, int& exit_code);

}  // namespace pbi::cli
