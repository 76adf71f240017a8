// pbi up on stand-in services: a `restart` line is started again when it dies, a plain
// line's end stops the rest with its exit code, --without leaves lines out, and a line
// whose executable is not built is skipped with a note.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "process.hpp"

namespace pbi::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct UpResult {
    int code;
    std::string out;
};

UpResult up(const std::string& launch_text, const std::string& extra = "")
{
    const fs::path file = fs::temp_directory_path() / ("pbi-up-test-" + std::to_string(::getpid()) + ".launch");
    std::ofstream(file) << launch_text;
    Process p({"/bin/sh", "-c", bin_dir() + "/pbi up " + file.string() + " " + extra + " 2>&1"});
    UpResult r{-1, ""};
    while (auto line = p.read_line(60s)) r.out += *line + "\n";
    r.code = p.wait(10s).value_or(-1);
    fs::remove(file);
    return r;
}

long count(const std::string& text, const std::string& what)
{
    long n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

TEST(Up, ARestartLineIsStartedAgainAndAPlainLineEndsTheRunWithItsCode)
{
    const UpResult r = up("restart pbi-test-exit 0.3 7   # dies every 0.3 s\npbi-test-exit 2.5 0\n");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_GE(count(r.out, "pbi-test-exit exited with 7; restarting it"), 3) << r.out;
    EXPECT_GE(count(r.out, "up "), 5) << r.out;
    EXPECT_NE(r.out.find("launch:2: pbi-test-exit exited with 0; stopping the rest"), std::string::npos) << r.out;
}

TEST(Up, AServiceThatFailsStopsTheRestWithAnError)
{
    const UpResult r = up("pbi-test-exit 30 0\npbi-test-exit 0.5 3\n");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("launch:2: pbi-test-exit exited with 3; stopping the rest"), std::string::npos) << r.out;
}

TEST(Up, RestartsAreLimited)
{
    const UpResult r = up("restart pbi-test-exit 0.05 1\npbi-test-exit 30 0\n");
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_EQ(count(r.out, "restarting it"), 10) << r.out;
    EXPECT_NE(r.out.find("(restarted too often); stopping the rest"), std::string::npos) << r.out;
}

TEST(Up, WithoutLeavesLinesOutAndUnbuiltExecutablesAreSkipped)
{
    const UpResult r = up("pbi-no-such-service --x\npbi-test-exit 0.2 0\npbi-test-exit 30 0\n", "--without pbi-test-exit");
    EXPECT_NE(r.out.find("launch:1: 'pbi-no-such-service' is not built"), std::string::npos) << r.out;
    EXPECT_EQ(count(r.out, "left out (--without)"), 2) << r.out;
    EXPECT_EQ(count(r.out, "up "), 0) << r.out;
    EXPECT_NE(r.out.find(": nothing to start"), std::string::npos) << r.out;
    EXPECT_EQ(r.code, 1);
}

}  // namespace
}  // namespace pbi::testing
