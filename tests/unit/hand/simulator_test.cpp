#include <gtest/gtest.h>

#include "hand/simulator.hpp"
#include "hand/vocabulary.hpp"

namespace pbi::hand {
namespace {

TEST(Simulator, SameSeedSameFramesOtherSeedOtherFrames)
{
    const UserProfile u = UserProfile::random("u", 11);
    const SimulatedSentence a = simulate_sentence(u, Side::kRight, {}, 5);
    const SimulatedSentence b = simulate_sentence(u, Side::kRight, {}, 5);
    const SimulatedSentence c = simulate_sentence(u, Side::kRight, {}, 6);
    ASSERT_EQ(a.readings.size(), b.readings.size());
    for (size_t i = 0; i < a.readings.size(); ++i) ASSERT_EQ(a.readings[i].angles, b.readings[i].angles);
    EXPECT_EQ(a.labels, b.labels);
    EXPECT_TRUE(a.readings.size() != c.readings.size() || a.readings[10].angles != c.readings[10].angles);
    const UserProfile v = UserProfile::random("v", 12);
    EXPECT_NE(u.gain, v.gain);
}

TEST(Simulator, TruthCoversTheSentenceAndLabelsMergeGarbage)
{
    const UserProfile u = UserProfile::random("u", 2);
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
        const SimulatedSentence s = simulate_sentence(u, seed % 2 ? Side::kLeft : Side::kRight, {}, seed);
        ASSERT_FALSE(s.truth.empty());
        EXPECT_EQ(s.truth.front().start, 0);
        EXPECT_EQ(s.truth.back().end, static_cast<int>(s.readings.size()) - 1);
        for (size_t i = 1; i < s.truth.size(); ++i) EXPECT_EQ(s.truth[i].start, s.truth[i - 1].end + 1);
        for (size_t i = 1; i < s.labels.size(); ++i) EXPECT_FALSE(s.labels[i] == "GBG" && s.labels[i - 1] == "GBG");
        for (const TruthWord& w : s.truth) {
            EXPECT_NE(find_gesture(w.symbol), nullptr) << w.symbol;
            EXPECT_EQ(w.target.has_value(), find_gesture(w.symbol)->cls == GestureClass::kPoint);
        }
    }
}

TEST(Simulator, TheTrueFingerRayHitsTheTrueTargetWhileHolding)
{
    const UserProfile u = UserProfile::random("u", 4);
    Performer p(u, Side::kLeft, 9);
    p.rest(0.5);
    p.perform(GestureRequest{.symbol = "PTL", .target = Eigen::Vector2d(3.0, -1.0), .hold = 1.0});
    const TruthWord& w = p.truth().back();
    ASSERT_EQ(w.symbol, "PTL");
    const TrueFrame& f = p.frames()[static_cast<size_t>(w.end)];
    auto hit = floor_hit(index_ray(f.angles, Side::kLeft, f.palm, HandGeometry{}.scaled(u.size)));
    ASSERT_TRUE(hit);
    // Only the tremor moves it.
    EXPECT_LT((*hit - Eigen::Vector3d(3.0, -1.0, 0)).norm(), 0.05);
}

TEST(Simulator, CalibratedGloveReadsGainTimesAngle)
{
    UserProfile u = UserProfile::random("u", 8);
    u.sensor_noise = 0;
    u.flat_error = 0;
    GloveSimulator g(u, Side::kRight, {}, {}, 1);
    TrueFrame f;
    f.angles[kIndexMcp] = 1.0;
    const auto r = g.measure(f);
    EXPECT_NEAR(r.angles[kIndexMcp], u.gain[kIndexMcp], 1e-9);
    EXPECT_NEAR(r.angles[kRingPip], 0.0, 1e-9);
}

}  // namespace
}  // namespace pbi::hand
