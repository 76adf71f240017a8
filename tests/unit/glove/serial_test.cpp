#include <gtest/gtest.h>

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstring>

#include "glove/serial.hpp"

namespace pbi::glove {
namespace {

using namespace hand;  // HandSample, Side, TransmitterMount, kNumJoints

HandSample sample(Side side, std::uint32_t seq)
{
    HandSample s;
    s.side = side;
    s.seq = seq;
    for (int j = 0; j < kNumJoints; ++j) s.angles[j] = 0.05 * j - 0.3;
    s.wrist.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
    s.wrist.translation() = Eigen::Vector3d(0.25, -0.5, 0.125);
    return s;
}

TEST(Serial, CrcIsCcittFalse)
{
    const char* check = "123456789";  // the published check value of CRC-16/CCITT-FALSE is 0x29B1
    EXPECT_EQ(crc16_ccitt(reinterpret_cast<const std::uint8_t*>(check), 9), 0x29B1);
}

TEST(Serial, FramesRoundTripThroughNoiseAndABrokenFrame)
{
    std::vector<std::uint8_t> wire = {0x00, 0xA5, 0x13};  // noise
    auto f1 = encode_frame(sample(Side::kLeft, 1));
    ASSERT_EQ(f1.size(), static_cast<size_t>(kSerialFrameBytes));
    auto bad = encode_frame(sample(Side::kRight, 2));
    bad[20] ^= 0x40;  // a flipped bit: the CRC fails
    auto f3 = encode_frame(sample(Side::kRight, 3));
    for (auto* f : {&f1, &bad, &f3}) wire.insert(wire.end(), f->begin(), f->end());
    FrameParser p;
    std::vector<HandSample> got;
    // Byte by byte, as a slow line delivers them.
    for (std::uint8_t b : wire)
        for (HandSample& s : p.push(&b, 1)) got.push_back(s);
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got[0].seq, 1u);
    EXPECT_EQ(got[0].side, Side::kLeft);
    EXPECT_EQ(got[1].seq, 3u);
    EXPECT_EQ(p.bad_frames(), 1);
    const HandSample want = sample(Side::kRight, 3);
    for (int j = 0; j < kNumJoints; ++j) EXPECT_NEAR(got[1].angles[j], want.angles[j], 1.0 / 8192);
    EXPECT_LT((got[1].wrist.translation() - want.wrist.translation()).norm(), 1e-4);
    EXPECT_TRUE(got[1].wrist.linear().isApprox(want.wrist.linear(), 1e-4));
}

TEST(Serial, ReadsAnEmulatedDeviceOnAPseudoTerminal)
{
    const int master = posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
    ASSERT_EQ(grantpt(master), 0);
    ASSERT_EQ(unlockpt(master), 0);
    const std::string slave = ptsname(master);
    TransmitterMount mount;
    mount.position = Eigen::Vector3d(1, 2, 0.5);
    auto src = SerialGloveSource::open(slave, 115200, mount, "ann");
    ASSERT_TRUE(src.ok()) << src.error().message();
    (*src)->silence_timeout_ms = 500;
    for (std::uint32_t i = 0; i < 5; ++i) {
        const auto f = encode_frame(sample(i % 2 ? Side::kLeft : Side::kRight, i));
        ASSERT_EQ(::write(master, f.data(), f.size()), static_cast<ssize_t>(f.size()));
    }
    for (std::uint32_t i = 0; i < 5; ++i) {
        auto t = (*src)->next();
        ASSERT_TRUE(t.ok()) << t.error().message();
        ASSERT_TRUE(t->has_value());
        EXPECT_EQ((*t)->sample.seq, i);
        EXPECT_EQ((*t)->sample.user_id, "ann");
        EXPECT_EQ((*t)->offset_ns, -1);
        // The pose comes in the transmitter frame and leaves in the world's.
        EXPECT_NEAR((*t)->sample.wrist.translation().x(), 1.25, 1e-4);
    }
    // Silence is an error, with the device's name.
    auto silent = (*src)->next();
    ASSERT_FALSE(silent.ok());
    EXPECT_EQ(silent.error().message(), slave + ": no data for 500 ms");
    ::close(master);
    EXPECT_EQ(SerialGloveSource::open("/nonexistent/tty", 115200, mount, "x").error().message().rfind(
                  "/nonexistent/tty: cannot open the glove's serial line", 0),
              0u);
    EXPECT_EQ(SerialGloveSource::open(slave, 1234, mount, "x").error().message(), slave + ": unsupported baud rate 1234");
}

}  // namespace
}  // namespace pbi::glove
