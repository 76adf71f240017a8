// Reads of a SampleLog (sample_log.hpp, ServiceRig::log) that the log itself leaves to its
// users:
//   take_all(commands)                      // what was logged from the read position on, now
//   ASSERT_TRUE(next_states(states, "cye", 3, 10s));
//   EXPECT_NEAR(newest(states, "cye").pose().x(), 3.5, 0.06);   // robot_watch.hpp
#pragma once

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "sample_log.hpp"

namespace pbi::testing {

// Every sample from the log's read position on, without waiting; the position moves past them.
template <class T, int kTimeoutS>
std::vector<T> take_all(SampleLog<T, kTimeoutS>& log)
{
    std::vector<T> all;
    while (auto s = log.next(std::chrono::milliseconds(0))) {
        all.push_back(*s);
    }
    return all;
}

// Whether `n` more states of `robot` arrive (counted from now) within the timeout; the
// newest is then robot_watch.hpp's newest(states, robot). States come at the robot's rate,
// so this is how a test lets a robot settle or sees that it stays put.
template <class Log>
bool next_states(Log& states, const std::string& robot, int n, std::chrono::milliseconds timeout)
{
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    states.skip_all();
    for (int i = 0; i < n; ++i) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (!states.wait([&](const auto& s) { return s.robot_id() == robot; }, std::max(left, std::chrono::milliseconds(0)))) {
            return false;
        }
    }
    return true;
}

}  // namespace pbi::testing
