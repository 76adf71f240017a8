// When pbi-robot's control loop ticks: every period (RobotNode::tick_period_wall_ns) from
// one period after the start. A loop that finds itself more than 50 periods behind (the
// process was stopped, the machine starved it) skips ahead: it runs one tick and counts
// the next period from now, rather than running every missed tick at once. No clock of
// its own: the caller passes the time (steady, nanoseconds).
#pragma once

#include <cstdint>

namespace pbi::robot_service {

class ControlClock {
public:
    ControlClock(int64_t period_ns, int64_t start_ns) : period_(period_ns), next_(start_ns + period_ns) {}

    struct Due {
        int64_t ticks = 0;   // control ticks to run now
        int64_t behind = 0;  // ns the loop was behind when it skipped ahead; 0: it did not
    };
    // The ticks due at `now_ns`, and the next deadline advanced past them.
    Due due(int64_t now_ns);
    // The next tick's deadline.
    int64_t next() const { return next_; }

private:
    static constexpr int64_t kMaxBehind = 50;  // periods

    const int64_t period_;
    int64_t next_;
};

}  // namespace pbi::robot_service
