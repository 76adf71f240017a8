// A Status checked under gtest in one line, its error's line in the failure:
//   EXPECT_TRUE(testing::succeeded(requests.write(stop)));
#pragma once

#include <gtest/gtest.h>

#include "base/status.hpp"

namespace pbi::testing {

inline ::testing::AssertionResult succeeded(const base::Status& s)
{
    if (s) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << s.error().message();
}

}  // namespace pbi::testing
