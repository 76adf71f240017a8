#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hand/calibration.hpp"

namespace pbi::hand {
namespace {

TEST(Calibration, FlatHandRecoversTheOffsets)
{
    std::mt19937_64 rng(5);
    std::normal_distribution<double> z(0.0, 1.0);
    Angles offset{}, gain{};
    for (int j = 0; j < kNumJoints; ++j) offset[j] = 0.2 * z(rng), gain[j] = 1 + 0.1 * z(rng);
    std::vector<Angles> flat;
    for (int i = 0; i < 100; ++i) {
        Angles raw{};
        for (int j = 0; j < kNumJoints; ++j) raw[j] = offset[j] + 0.001 * z(rng);  // angle 0 flat
        flat.push_back(raw);
    }
    GloveCalibration c;
    ASSERT_EQ(calibrate_flat(flat, c), "");
    for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(c.offset[j], offset[j], 0.001) << joint_name(j);
    // A bent joint reads gain * angle after the offset is gone (gain stays nominal).
    Angles raw{};
    for (int j = 0; j < kNumJoints; ++j) raw[j] = gain[j] * 0.5 + offset[j];
    const Angles a = c.apply(raw);
    for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(a[j], gain[j] * 0.5, 0.001);
}

TEST(Calibration, AHandThatMovedIsRefusedNamingTheSensor)
{
    std::vector<Angles> flat(10);
    for (int i = 0; i < 10; ++i) flat[i][kIndexPip] = 0.1 * i;
    GloveCalibration c;
    const std::string why = calibrate_flat(flat, c);
    EXPECT_NE(why.find("index_pip"), std::string::npos) << why;
    EXPECT_NE(why.find("calibrate again"), std::string::npos) << why;
    EXPECT_EQ(calibrate_flat({}, c), "calibration: no readings of the flat hand");
}

TEST(Calibration, TransmitterMountMovesPosesIntoTheWorld)
{
    TransmitterMount m;
    m.position = Eigen::Vector3d(1, 2, 0);
    m.yaw = 3.14159265358979323846 / 2;
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(1, 0, 0.5);
    const Eigen::Isometry3d w = m.to_world(p);
    // By hand: x of the transmitter is y of the world.
    EXPECT_NEAR(w.translation().x(), 1.0, 1e-12);
    EXPECT_NEAR(w.translation().y(), 3.0, 1e-12);
    EXPECT_NEAR(w.translation().z(), 0.5, 1e-12);
    EXPECT_TRUE(m.to_transmitter(w).isApprox(p, 1e-12));
}

}  // namespace
}  // namespace pbi::hand
