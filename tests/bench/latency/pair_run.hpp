// One ping program against one pong program, each a process: bin/<pong> --pong, then
// bin/<ping> --ping SIZE --seconds S, whose RESULT line (round_trips.hpp) is the figures.
// pbi-bench-latency runs its pairs so; pbi-bench-reflex runs the plain vendor pair for its floor.
#pragma once

#include <signal.h>

#include <chrono>
#include <iostream>
#include <string>

#include "process.hpp"
#include "round_trips.hpp"

namespace pbi::bench {

// The pair's figures; empty (count 0) when the pong did not start or the ping gave no result.
inline Figures measure_pair(const std::string& bin, const std::string& ping_program, const std::string& pong_program,
                            std::size_t size, double seconds)
{
    using namespace std::chrono_literals;
    testing::Process pong({bin + "/" + pong_program, "--pong"});
    if (!pong.wait_for_line("ready", 20s)) {
        std::cerr << pong_program << " did not start\n";
        return {};
    }
    testing::Process pinger({bin + "/" + ping_program, "--ping", std::to_string(size), "--seconds", std::to_string(seconds)});
    Figures f;
    if (auto line = pinger.wait_for_line("RESULT", std::chrono::milliseconds(static_cast<int>(seconds * 1000) + 60000))) {
        f = parse_result(*line);
    }
    pinger.wait(20s);
    pong.signal(SIGTERM);
    pong.wait(20s);
    return f;
}

}  // namespace pbi::bench
