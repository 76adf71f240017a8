#include <gtest/gtest.h>

#include "gesture/msg.hpp"

namespace pbi::gesture {
namespace {

TEST(Msg, GestureEventCarriesEveryParameterKind)
{
    SpottedGesture g;
    g.symbol = "PT2";
    g.hands = Hands::kBoth;
    g.start_ns = 1;
    g.end_ns = 2;
    g.params.push_back(Param{"class", Param::Kind::kWord, {}, {}, "Point"});
    g.params.push_back(Param{"corners", Param::Kind::kPoints, {}, {Eigen::Vector3d(1, 2, 0), Eigen::Vector3d(3, 4, 0)}, ""});
    g.params.push_back(Param{"speed", Param::Kind::kScalar, {0.5}, {}, ""});
    const msg::GestureEvent e = to_msg(g, "id");
    EXPECT_EQ(e.hand(), msg::HAND_BOTH);
    ASSERT_EQ(e.parameters().size(), 3u);
    EXPECT_EQ(e.parameters()[0].kind(), msg::PARAMETER_WORD);
    EXPECT_EQ(e.parameters()[1].points()[1].y(), 4.0);
    EXPECT_EQ(e.parameters()[2].values()[0], 0.5);
}

}  // namespace
}  // namespace pbi::gesture
