// What a test that drives pbi-robot with PrimitiveCommands waits for, read from a
// SampleLog of pbi/primitive/status (ServiceRig::log, or a test's own):
//   auto s = primitive_status(statuses, "g1", [](const msg::PrimitiveStatus& x) { return x.state() == msg::PRIMITIVE_RUNNING; }, 20s);
//   EXPECT_EQ(primitive_end(statuses, "g1", 40s).state(), msg::PRIMITIVE_SUCCEEDED);
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include <pbi_idl/pbi.h>

#include "sample_log.hpp"

namespace pbi::testing {

// Whether a primitive in state `s` has ended (no more statuses follow for its command).
inline bool terminal(msg::PrimitiveState s)
{
    return s == msg::PRIMITIVE_SUCCEEDED || s == msg::PRIMITIVE_FAILED || s == msg::PRIMITIVE_PREEMPTED ||
           s == msg::PRIMITIVE_REJECTED;
}

// The first status of command `id` that satisfies `pred`, waiting for it until the timeout.
template <class Log>
std::optional<msg::PrimitiveStatus> primitive_status(Log& statuses, const std::string& id,
                                                     const std::function<bool(const msg::PrimitiveStatus&)>& pred,
                                                     std::chrono::milliseconds timeout)
{
    return statuses.find([&](const msg::PrimitiveStatus& s) { return s.command_id() == id && pred(s); }, timeout);
}

// The terminal status of command `id`; at the timeout, a RUNNING status whose message says
// that none came (so that a test's EXPECT on the state fails with that message).
template <class Log>
msg::PrimitiveStatus primitive_end(Log& statuses, const std::string& id, std::chrono::milliseconds timeout)
{
    if (auto s = primitive_status(statuses, id, [](const msg::PrimitiveStatus& x) { return terminal(x.state()); }, timeout)) {
        return *s;
    }
    msg::PrimitiveStatus none;
    none.message("no terminal status within the timeout");
    none.state(msg::PRIMITIVE_RUNNING);
    return none;
}

}  // namespace pbi::testing
