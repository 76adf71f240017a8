// Errors as values for the HMM toolkit: base's (base/status.hpp).
//
// Every operation whose input comes from outside (a model file, a data file, frames from a
// glove) returns Expected<T> or Status instead of throwing.
#pragma once

#include <string>

#include "base/status.hpp"

namespace pbi::hmm {

using base::Error;
using base::Expected;
using base::Status;

}  // namespace pbi::hmm

namespace pbi::hmm {
// prefix + number, e.g. numbered("s", 3) == "s3". (Spelled out because GCC 12 warns falsely
// with -Wrestrict on `"s" + std::to_string(i)` under -O3.)
inline std::string numbered(std::string prefix, long n) {
  prefix += std::to_string(n);
  return prefix;
}
}  // namespace pbi::hmm
