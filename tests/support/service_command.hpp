// The argv of a built executable for a Process the test owns itself, where ServiceRig::start
// does not fit: a service whose log (stderr) the test reads, one that must exit non-zero, or
// one that needs more environment than the rig's.
//   Process arbiter(logged_command("pbi-arbiter", {"--config", cfg}), rig.env());
//   ASSERT_TRUE(arbiter.wait_for_line("refused kind=", 20s));
//   EXPECT_TRUE(exit_line(arbiter, "refused=6"));      // its summary at SIGTERM
//   EXPECT_EQ(arbiter.wait(10s), 0);
#pragma once

#include <signal.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "process.hpp"

namespace pbi::testing {

// {build/bin/<program>, args...}.
inline std::vector<std::string> service_command(const std::string& program, const std::vector<std::string>& args = {})
{
    std::vector<std::string> argv{bin_dir() + "/" + program};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
}

// build/bin/<program> with `args`, its stderr on the stdout that Process reads: /bin/sh
// execs it (the Process's pid is the program's, signals reach it), the arguments passed as
// they are, without quoting.
inline std::vector<std::string> logged_command(const std::string& program, const std::vector<std::string>& args = {})
{
    std::vector<std::string> argv{"/bin/sh", "-c", "exec \"$0\" \"$@\" 2>&1"};
    const std::vector<std::string> command = service_command(program, args);
    argv.insert(argv.end(), command.begin(), command.end());
    return argv;
}

// SIGTERM to `p`, then its output read to the end (each line within `timeout` of the one
// before); the last line that contains `text`, the exit summary a service logs. The exit
// code is the caller's to check (p.wait).
inline std::optional<std::string> exit_line(Process& p, const std::string& text,
                                            std::chrono::milliseconds timeout = std::chrono::seconds(10))
{
    p.signal(SIGTERM);
    std::optional<std::string> found;
    while (auto line = p.read_line(timeout)) {
        if (line->find(text) != std::string::npos) found = line;
    }
    return found;
}

}  // namespace pbi::testing
