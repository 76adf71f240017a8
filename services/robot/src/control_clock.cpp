#include "robot_service/control_clock.hpp"

namespace pbi::robot_service {

ControlClock::Due ControlClock::due(int64_t now_ns)
{
    Due d;
    if (now_ns - next_ > kMaxBehind * period_) {
        d.behind = now_ns - next_;
        next_ = now_ns;
    }
    while (now_ns >= next_) {
        ++d.ticks;
        next_ += period_;
    }
    return d;
}

}  // namespace pbi::robot_service
