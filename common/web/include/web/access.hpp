// The access token a client shows, and its check: what the GUI and the Foxglove bridge
// require before a client may command the robot.
#pragma once

#include <string>
#include <string_view>

namespace pbi::web {

// The access token of a token file: its first line without surrounding blanks, at least 16
// characters (e.g. `openssl rand -hex 16 > token`). Throws base::ConfigError, `where`
// (the config's file:line:key) first, when unreadable or too short.
std::string read_token_file(const std::string& where, const std::string& path);

// True when `given` is `expected`; takes time in the length of `expected`, whatever `given` is.
bool same_token(const std::string& expected, const std::string& given);

// The value of `name` in a request target's query ("/?token=abc&x=1" -> "abc"; percent
// escapes decoded), empty when it is not there.
std::string query_value(std::string_view target, std::string_view name);

}  // namespace pbi::web
