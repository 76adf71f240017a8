// The text of an error a test expects to be thrown, so that a test checks it in one line:
//   EXPECT_EQ(thrown<PolicyError>([&] { PolicyTree::parse(yaml, "p.yaml"); }), "p.yaml:3: ...");
// Returns the what() of the E that `f` throws, or "(nothing thrown)" when `f` returns;
// another exception goes on (the test fails with it).
#pragma once

#include <string>
#include <utility>

namespace pbi::testing {

inline constexpr const char* kNothingThrown = "(nothing thrown)";

template <class E, class F>
std::string thrown(F&& f)
{
    try {
        std::forward<F>(f)();
    } catch (const E& e) {
        return e.what();
    }
    return kNothingThrown;
}

}  // namespace pbi::testing
