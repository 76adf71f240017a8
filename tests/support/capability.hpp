// A capability a test needs that a machine may lack (a browser, network namespaces, a
// sound server, a data set). On a developer's machine the test skips and says what is
// missing; in CI (CI=true, or PBI_REQUIRE_ALL=1) it fails instead, so that a green run
// means every capability was exercised. deploy/install-deps.sh installs them all.
#pragma once

#include <cstdlib>
#include <string_view>

#include <gtest/gtest.h>

namespace pbi::testing {

inline bool require_all_capabilities()
{
    const char* ci = std::getenv("CI");
    const char* all = std::getenv("PBI_REQUIRE_ALL");
    return (ci != nullptr && std::string_view(ci) == "true") || (all != nullptr && std::string_view(all) == "1");
}

}  // namespace pbi::testing

// In a test body, SetUp or a void helper: when `available` is false, returns, skipping the
// test (or, in CI, failing it) with the message streamed after it:
//   PBI_REQUIRE_CAPABILITY(fs::exists("/usr/bin/chromium")) << "no /usr/bin/chromium";
#define PBI_REQUIRE_CAPABILITY(available)                                                              \
    if (available) {                                                                                   \
    } else                                                                                             \
        return ::testing::internal::AssertHelper(                                                      \
                   ::pbi::testing::require_all_capabilities() ? ::testing::TestPartResult::kFatalFailure \
                                                              : ::testing::TestPartResult::kSkip,       \
                   __FILE__, __LINE__,                                                                 \
                   ::pbi::testing::require_all_capabilities() ? "missing capability (CI requires it)"  \
                                                              : "missing capability") = ::testing::Message()
