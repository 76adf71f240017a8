#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <pbi_idl/pbi_reflect.hpp>

#include "hand/msg.hpp"

namespace pbi::hand {
namespace {

HandSample sample()
{
    HandSample s;
    s.side = Side::kLeft;
    s.user_id = "ann";
    s.stamp_ns = 123456789;
    s.seq = 7;
    for (int j = 0; j < kNumJoints; ++j) s.angles[j] = 0.01 * j;
    s.wrist.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    s.wrist.translation() = Eigen::Vector3d(1, -2, 1.2);
    return s;
}

TEST(Msg, GloveSampleRoundTrip)
{
    const HandSample s = sample();
    const msg::GloveSample m = to_msg(s);
    EXPECT_EQ(m.hand(), msg::HAND_LEFT);
    auto back = from_msg(m);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->angles, s.angles);
    EXPECT_TRUE(back->wrist.isApprox(s.wrist, 1e-12));
    EXPECT_EQ(back->seq, 7u);
    msg::GloveSample both = m;
    both.hand(msg::HAND_BOTH);
    EXPECT_EQ(from_msg(both).error().message(), "GloveSample field 'hand': 2 is not HAND_LEFT or HAND_RIGHT");
}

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

TEST(Msg, RecordingReadsEchoLinesAndNamesABadLine)
{
    const std::string path = ::testing::TempDir() + "/glove_recording.jsonl";
    {
        std::ofstream f(path);
        f << msg::to_json(to_msg(sample())).dump() << "\n\n# comment\n";
        f << "{\"hand\":\"HAND_RIGHT\",\"bogus\":1}\n";
    }
    auto r = RecordingReader::open(path);
    ASSERT_TRUE(r.ok());
    auto first = r->next();
    ASSERT_TRUE(first.ok() && first->has_value());
    EXPECT_EQ((*first)->user_id, "ann");
    auto second = r->next();
    ASSERT_FALSE(second.ok());
    EXPECT_EQ(second.error().message().rfind(path + ":4: unknown field 'bogus'", 0), 0u) << second.error().message();
    EXPECT_FALSE(RecordingReader::open(path + ".missing").ok());
    std::remove(path.c_str());
}

}  // namespace
}  // namespace pbi::hand
