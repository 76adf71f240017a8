// The access token a client shows, and its check: what the GUI and the Foxglove bridge
// require before a client may command the robot.
#pragma once

#include <string>
#include <string_view>

namespace pbi::web {

// True when `given` is `expected`; takes time in the length of `expected`, whatever `given` is.
bool same_token(const std::string& expected, const std::string& given);

// The value of `name` in a request target's query ("/?token=abc&x=1" -> "abc"; percent
// escapes decoded), empty when it is not there.
std::string query_value(std::string_view target, std::string_view name);

}  // namespace pbi::web
