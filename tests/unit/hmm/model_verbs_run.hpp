// `pbi ARGS...` with only the `pbi model` verbs, run in this process, for the model verb
// tests: the exit code `pbi` would give (0; CLI11's for bad arguments; a failed verb's
// CLI::RuntimeError, which CLI11 counts as a ParseError, with the verb's code).
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "model_verbs.hpp"

namespace pbi::cli::testing {

inline int run(std::vector<std::string> args) {
  CLI::App app("pbi");
  pbi::cli::add_model_verbs(app);
  std::vector<const char*> argv = {"pbi"};
  for (auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}

}  // namespace pbi::cli::testing
