// Benchmarks and test peers (no gtest): a write they cannot go on without.
//   testing::must(out.write(probe), "pbi-bench-latency");
// A refusal ends the process with the error's line, so a figure is never measured over
// samples that were not sent. Under gtest, EXPECT_TRUE(testing::succeeded(...)) instead.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "base/status.hpp"

namespace pbi::testing {

inline void must(const base::Status& s, const char* program)
{
    if (!s) {
        std::fprintf(stderr, "%s: %s\n", program, s.error().message().c_str());
        std::exit(1);
    }
}

}  // namespace pbi::testing
