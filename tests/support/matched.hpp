// Readiness proven for several endpoints at once: each of `endpoints` (bus::Publisher,
// bus::Subscriber, a ReaderLog's reader) waits, in order, until it has matched `count` peers
// on both sides (its wait_for_matched), each within `timeout`; the first that does not ends
// the check and is named by its place in the list.
//   ASSERT_TRUE(all_matched(1, 20s, speech, commands, suggestions.reader));
#pragma once

#include <chrono>
#include <cstddef>

#include <gtest/gtest.h>

#include "bus/bus.hpp"

namespace pbi::testing {

template <class... Endpoints>
::testing::AssertionResult all_matched(std::size_t count, bus::Timeout timeout, const Endpoints&... endpoints)
{
    std::size_t at = 0;
    if (((++at, endpoints.wait_for_matched(count, timeout)) && ...)) {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "endpoint " << at << " of " << sizeof...(endpoints) << " did not match " << count
                                         << " within " << std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count()
                                         << " ms";
}

}  // namespace pbi::testing
