// A folder of a test's own, removed when the test ends:
//   TempDir dir("store");                 // /tmp/pbi-store-<pid>-<test name>
//   const std::string f = dir.file("programs.pb");
// Named after the running test, so parallel tests and repeated runs never share one.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace pbi::testing {

class TempDir {
public:
    explicit TempDir(const std::string& prefix)
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string test = info != nullptr ? info->name() : "suite";
        std::replace(test.begin(), test.end(), '/', '_');  // a parameterised test's name has one
        path_ = std::filesystem::temp_directory_path() / ("pbi-" + prefix + "-" + std::to_string(::getpid()) + "-" + test);
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir()
    {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& path() const { return path_; }
    // path()/name, as a string.
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    // Writes `text` to path()/name; returns its path.
    std::string write(const std::string& name, const std::string& text) const
    {
        std::ofstream(path_ / name) << text;
        return file(name);
    }
    // How many entries the folder holds (a test that no temporary file is left behind).
    std::size_t entries() const
    {
        std::size_t n = 0;
        for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(path_)) ++n;
        return n;
    }

private:
    std::filesystem::path path_;
};

}  // namespace pbi::testing
