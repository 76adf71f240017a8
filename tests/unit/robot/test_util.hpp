// Helpers for the robot tests (and pbi-bench-robot): calls built in one line, a map
// sized for a world, an executor run to the end of a command in simulated time.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "robot/executor.hpp"
#include "robot/mobile_executor.hpp"
#include "thrown.hpp"
#include <pbi_idl/parameters.hpp>

namespace pbi::robot::test {

inline msg::Parameter point(const std::string& name, double x, double y) { return msg::point_parameter(name, x, y); }

inline msg::Parameter scalar(const std::string& name, double v) { return msg::scalar_parameter(name, v); }

inline msg::Parameter word(const std::string& name, const std::string& w) { return msg::word_parameter(name, w); }

inline msg::PrimitiveCall call(const std::string& name, std::vector<msg::Parameter> params = {})
{
    return msg::primitive_call(name, std::move(params));
}

// The mobile executor's defaults with a map of the world's room and 1 m around it.
inline MobileParams params_for(const World& w)
{
    MobileParams p;
    p.map.origin = {w.room.min.x - 1, w.room.min.y - 1};
    p.map.width = static_cast<int>(std::ceil((w.room.max.x - w.room.min.x + 2) / p.map.resolution));
    p.map.height = static_cast<int>(std::ceil((w.room.max.y - w.room.min.y + 2) / p.map.resolution));
    return p;
}

// Why make_executor refuses `kind` with `file` (its app::ConfigError), or
// testing::kNothingThrown when it builds one.
inline std::string executor_error(const std::string& kind, app::ConfigFile& file, const std::string& config_dir)
{
    return testing::thrown<app::ConfigError>([&] { (void)make_executor(kind, file, config_dir); });
}

// The last update of `id` among `updates`, if any.
inline std::optional<StatusUpdate> last_of(const Updates& updates, const std::string& id)
{
    std::optional<StatusUpdate> found;
    for (const auto& u : updates) {
        if (u.command_id == id) {
            found = u;
        }
    }
    return found;
}

inline bool terminal(msg::PrimitiveState s)
{
    return s == msg::PRIMITIVE_SUCCEEDED || s == msg::PRIMITIVE_FAILED || s == msg::PRIMITIVE_PREEMPTED ||
           s == msg::PRIMITIVE_REJECTED;
}

// Submits `c` and steps at 50 Hz until it ends or `limit` simulated seconds pass.
inline StatusUpdate run(Executor& ex, const std::string& id, const msg::PrimitiveCall& c, double limit = 300,
                        double* elapsed = nullptr)
{
    auto u = last_of(ex.submit(id, c), id);
    double t = 0;
    while (u && !terminal(u->state) && t < limit) {
        if (auto n = last_of(ex.step(0.02), id)) {
            u = n;
        }
        t += 0.02;
    }
    if (elapsed) {
        *elapsed = t;
    }
    return u ? *u : StatusUpdate{id, c.primitive(), msg::PRIMITIVE_RUNNING, 0, "timed out in the test"};
}

}  // namespace pbi::robot::test
