#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hand/kinematics.hpp"

namespace pbi::hand {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Kinematics, FlatHandPointsAlongTheSplayedPalmAxis)
{
    const HandGeometry g;
    const Ray r = index_ray_in_palm(Angles{}, Side::kRight, g);
    // By hand: the finger is straight, turned by the splay angle towards the thumb (+y).
    EXPECT_NEAR(r.direction.x(), std::cos(g.index_splay), 1e-12);
    EXPECT_NEAR(r.direction.y(), std::sin(g.index_splay), 1e-12);
    EXPECT_NEAR(r.direction.z(), 0.0, 1e-12);
    const double len = g.index_proximal + g.index_middle + g.index_distal;
    EXPECT_NEAR((r.origin - g.index_mcp).norm(), len, 1e-12);
}

TEST(Kinematics, KnuckleBentNinetyDegreesPointsIntoThePalmOnEitherHand)
{
    Angles a{};
    a[kIndexMcp] = kPi / 2;
    const Ray right = index_ray_in_palm(a, Side::kRight);
    const Ray left = index_ray_in_palm(a, Side::kLeft);
    // A right palm frame's z is the back of the hand, a left one's the palm.
    EXPECT_NEAR(right.direction.z(), -1.0, 1e-12);
    EXPECT_NEAR(left.direction.z(), 1.0, 1e-12);
    EXPECT_NEAR(right.direction.x(), 0.0, 1e-12);
}

TEST(Kinematics, PipAndDipBendTheTipFurther)
{
    Angles a{};
    a[kIndexPip] = kPi / 2;
    const HandGeometry g;
    const Ray r = index_ray_in_palm(a, Side::kRight, g);
    // Proximal along the splayed axis, middle and distal straight down: tip - mcp by hand.
    const Eigen::Vector3d along(std::cos(g.index_splay), std::sin(g.index_splay), 0);
    const Eigen::Vector3d tip = g.index_mcp + g.index_proximal * along - (g.index_middle + g.index_distal) * Eigen::Vector3d::UnitZ();
    EXPECT_LT((r.origin - tip).norm(), 1e-12);
    EXPECT_LT((r.direction - (tip - g.index_mcp).normalized()).norm(), 1e-12);
}

TEST(Kinematics, FloorHitOfAKnownRay)
{
    const Ray r{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, -1).normalized()};
    auto hit = floor_hit(r);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->x(), 1.0, 1e-12);
    EXPECT_NEAR(hit->y(), 0.0, 1e-12);
    EXPECT_FALSE(floor_hit(Ray{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0.1).normalized()}));
    EXPECT_FALSE(floor_hit(Ray{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(100, 0, -1).normalized()}, 20.0));
}

TEST(Kinematics, AimedPalmMakesTheRayHitTheTarget)
{
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 50; ++trial) {
        Angles a{};
        a[kIndexMcp] = 0.3 * u(rng);
        a[kIndexPip] = 0.3 * u(rng);
        a[kMiddleIndexAbduction] = 0.2 * u(rng);
        const Side side = trial % 2 ? Side::kLeft : Side::kRight;
        const Eigen::Vector3d wrist(u(rng), u(rng), 1.0 + 0.4 * u(rng));
        const Eigen::Vector3d target(1 + 3 * u(rng), -2 + 4 * u(rng), 0);
        const Ray palm = index_ray_in_palm(a, side);
        const Eigen::Isometry3d pose = aim_palm(palm, side, wrist, target, 0.3 * (u(rng) - 0.5));
        EXPECT_TRUE(pose.linear().isUnitary(1e-9));
        EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-9);
        auto hit = floor_hit(index_ray(a, side, pose));
        ASSERT_TRUE(hit);
        EXPECT_LT((*hit - target).norm(), 1e-6) << "trial " << trial;
    }
}

}  // namespace
}  // namespace pbi::hand
