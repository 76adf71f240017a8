// The schema text every PBI channel carries: idl/pbi.idl as it was at build time.
#pragma once

#include <string_view>

namespace pbi::record {

inline constexpr std::string_view kSchemaEncoding = "omgidl";
inline constexpr std::string_view kMessageEncoding = "cdr";

// The full text of idl/pbi.idl (every type of every topic, module pbi::msg).
std::string_view pbi_idl_text();

}  // namespace pbi::record
