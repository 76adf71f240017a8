// `pbi model ...`: train, adapt, recognise, score, evaluate (and generate) HMM gesture models
// on a user's own data: a folder of frame files (one frame per line) and a manifest of label
// sequences (see common/hmm/include/hmm/io.hpp for both formats), or a UEA archive `.ts`
// file (common/hmm/include/hmm/uea_ts.hpp) for isolated training (`train --ts`) and
// classification (`evaluate --ts`: accuracy and confusion matrix).
#pragma once

#include <CLI/CLI.hpp>

namespace pbi::cli {

// Adds the `model` subcommand and its verbs to `pbi`. A verb that fails prints one line
// ("pbi model <verb>: <reason>") to stderr and exits through CLI::RuntimeError(1).
void add_model_verbs(CLI::App& pbi);

}  // namespace pbi::cli
