// What a benchmark needs around the services it starts: a folder of its own,
// /tmp/pbi-<name>-<pid> (made empty, removed at the end), and a DDS partition of its own,
// set in this process (PBI_PARTITION) and given to its children through env(). A test
// uses ServiceRig instead, which adds the test's participant and its checks.
//
//   testing::Scratch scratch("bench-robot");
//   testing::Process robot({testing::bin_dir() + "/pbi-robot", "--config", scratch.write("b.yaml", "log_level: warn\n")},
//                          scratch.env());
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "process.hpp"

namespace pbi::testing {

class Scratch {
public:
    explicit Scratch(const std::string& name)
        : dir_(std::filesystem::temp_directory_path() / ("pbi-" + name + "-" + std::to_string(::getpid())))
    {
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
        const std::string partition = unique_partition();
        env_ = {partition};
        ::setenv("PBI_PARTITION", partition.substr(partition.find('=') + 1).c_str(), 1);
    }
    ~Scratch()
    {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;

    const std::filesystem::path& dir() const { return dir_; }
    // Writes `text` to dir()/name; returns its path.
    std::string write(const std::string& name, const std::string& text) const
    {
        const auto p = dir_ / name;
        std::ofstream(p) << text;
        return p.string();
    }
    // {"PBI_PARTITION=..."}
    const std::vector<std::string>& env() const { return env_; }

private:
    std::filesystem::path dir_;
    std::vector<std::string> env_;
};

}  // namespace pbi::testing
