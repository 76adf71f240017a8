// A configuration given as text, for the unit test of a config loader: the text is written
// to a file in a folder of the running test's own (TempDir) while `load` reads it, and a
// refusal is shown with that file's path as FILE, so that the test writes it out in full:
//   const auto c = from_config_text("rate: 5\n", [](const std::string& path) { return Config::load(path); });
//   EXPECT_EQ(config_error<app::ConfigError>("rate: 900\n", load), "FILE:1: key 'rate': value 900 is out of range [1, 100]");
#pragma once

#include <string>

#include "temp_dir.hpp"
#include "thrown.hpp"

namespace pbi::testing {

// What `load(path)` returns for a file holding `text`; the file is gone afterwards.
template <class F>
auto from_config_text(const std::string& text, F&& load)
{
    const TempDir dir("config");
    return load(dir.write("config.yaml", text));
}

// The message of the E that `load(path)` throws for a file holding `text`, every mention of
// the file's path in it replaced by "FILE"; kNothingThrown when it loads.
template <class E, class F>
std::string config_error(const std::string& text, F&& load)
{
    const TempDir dir("config");
    const std::string path = dir.write("config.yaml", text);
    std::string why = thrown<E>([&] { load(path); });
    for (std::size_t at = why.find(path); at != std::string::npos; at = why.find(path, at)) {
        why.replace(at, path.size(), "FILE");
    }
    return why;
}

}  // namespace pbi::testing
