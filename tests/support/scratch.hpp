// What a benchmark needs around the services it starts: a folder of its own,
// /tmp/pbi-<name>-<pid> (made empty, removed at the end), and a DDS partition of its own,
// set in this process (PBI_PARTITION) and given to its children through env(). A test
// uses ServiceRig (and TempDir, named after the test) instead; both need gtest, which a
// benchmark does not link.
//
//   const testing::Scratch scratch("bench-robot");
//   testing::Process robot({testing::bin_dir() + "/pbi-robot", "--config", scratch.write("b.yaml", "log_level: warn\n")},
//                          scratch.env());
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "process.hpp"

namespace pbi::testing {

class Scratch {
public:
    explicit Scratch(const std::string& name)
        : dir_(made(std::filesystem::temp_directory_path() / ("pbi-" + name + "-" + std::to_string(::getpid())))),
          env_{unique_partition()}
    {
        ::setenv("PBI_PARTITION", env_[0].substr(env_[0].find('=') + 1).c_str(), 1);
    }

    const std::filesystem::path& dir() const { return *dir_; }
    // Writes `text` to dir()/name; returns its path.
    std::string write(const std::string& name, const std::string& text) const
    {
        std::ofstream(*dir_ / name) << text;
        return (*dir_ / name).string();
    }
    // {"PBI_PARTITION=..."}
    const std::vector<std::string>& env() const { return env_; }

private:
    // The folder is removed with its owner (and the Scratch cannot be copied).
    struct RemoveAll {
        void operator()(const std::filesystem::path* p) const
        {
            std::error_code ec;
            std::filesystem::remove_all(*p, ec);
            delete p;
        }
    };
    static std::unique_ptr<const std::filesystem::path, RemoveAll> made(const std::filesystem::path& p)
    {
        std::filesystem::remove_all(p);
        std::filesystem::create_directories(p);
        return std::unique_ptr<const std::filesystem::path, RemoveAll>(new std::filesystem::path(p));
    }

    const std::unique_ptr<const std::filesystem::path, RemoveAll> dir_;
    const std::vector<std::string> env_;
};

}  // namespace pbi::testing
