// pbi-robot's entry gate: what arrives on its topics is checked before the node sees it,
// by an app::EntryGate per topic (service.hpp). A sample with a NaN or infinite field is
// refused by msg::first_non_finite (in the gate, counted through app::Refusals); a finite
// but absurd one by absurd() here, the gate's plausibility check: a number no robot
// command or simulated obstacle can mean, whatever its unit (m, m/s, rad, s):
//   - a parameter value or point coordinate beyond +-kMaxMagnitude (1e6: a Goto to 1e300,
//     a velocity of 1e9),
//   - more than kMaxParameters parameters or kMaxElements values / points in one,
//   - an obstacle corner beyond +-kMaxMagnitude m.
// Each reason names the field path (as first_non_finite does) and the value. The bounds
// are far outside anything meaningful, so that a sane command is never refused here; the
// executor's own checks (map extent, speed limits of its ParameterSpecs) stay the ones that
// decide what a robot can do.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include <spdlog/fmt/fmt.h>

#include <pbi_idl/pbi.h>

namespace pbi::robot_service {

inline constexpr double kMaxMagnitude = 1e6;
inline constexpr std::size_t kMaxParameters = 64;
inline constexpr std::size_t kMaxElements = 10000;

namespace detail {
inline std::optional<std::string> beyond(const std::string& path, double v)
{
    if (std::abs(v) > kMaxMagnitude) {
        return fmt::format("{} = {:g} beyond +-{:g}", path, v, kMaxMagnitude);
    }
    return std::nullopt;
}
}  // namespace detail

// The first absurd field of a command, or nothing.
inline std::optional<std::string> absurd(const msg::PrimitiveCommand& c)
{
    const auto& params = c.call().parameters();
    if (params.size() > kMaxParameters) {
        return fmt::format("call.parameters: {} parameters, more than {}", params.size(), kMaxParameters);
    }
    for (std::size_t i = 0; i < params.size(); ++i) {
        const msg::Parameter& p = params[i];
        const std::string at = fmt::format("call.parameters[{}]", i);
        if (p.values().size() > kMaxElements || p.points().size() > kMaxElements) {
            return fmt::format("{} ({}): {} values and {} points, more than {}", at, p.name(), p.values().size(),
                               p.points().size(), kMaxElements);
        }
        for (std::size_t j = 0; j < p.values().size(); ++j) {
            if (auto why = detail::beyond(fmt::format("{}.values[{}] ({})", at, j, p.name()), p.values()[j])) {
                return why;
            }
        }
        for (std::size_t j = 0; j < p.points().size(); ++j) {
            const msg::Point3& q = p.points()[j];
            const std::string pt = fmt::format("{}.points[{}]", at, j);
            for (auto [axis, v] : {std::pair{".x", q.x()}, std::pair{".y", q.y()}, std::pair{".z", q.z()}}) {
                if (auto why = detail::beyond(pt + axis + " (" + p.name() + ")", v)) {
                    return why;
                }
            }
        }
    }
    return std::nullopt;
}

inline std::optional<std::string> absurd(const msg::SimObstacle& o)
{
    for (auto [field, v] : {std::pair{"x_min", o.x_min()}, std::pair{"y_min", o.y_min()}, std::pair{"x_max", o.x_max()},
                            std::pair{"y_max", o.y_max()}}) {
        if (auto why = detail::beyond(field, v)) {
            return why;
        }
    }
    return std::nullopt;
}

// The arbiter's status carries no number a robot acts on: only the non-finite check.
inline std::optional<std::string> absurd(const msg::ArbitrationStatus&) { return std::nullopt; }

// The answer to a refused command: REJECTED with the reason, stamped `now_ns` (system clock).
inline msg::PrimitiveStatus refusal_status(const msg::PrimitiveCommand& c, const std::string& why, int64_t now_ns)
{
    msg::PrimitiveStatus s;
    s.robot_id(c.robot_id());
    s.command_id(c.command_id());
    s.primitive(c.call().primitive());
    s.stamp(now_ns);
    s.state(msg::PRIMITIVE_REJECTED);
    s.progress(0);
    s.message("refused at pbi-robot's entry: " + why);
    return s;
}

}  // namespace pbi::robot_service
