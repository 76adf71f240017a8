// A glove and tracker on a serial line, behind the GloveSource interface.
//
// There is no glove here, so the wire format is PBI's own, modelled on a CyberGlove's
// binary stream with the tracker's pose appended; a device bridge (or the pseudo-terminal
// emulator in the tests) speaks it. One frame, 73 bytes, little endian:
//   0xA5 0x5A                       sync
//   'L' or 'R'                      hand
//   uint32 seq                      +1 per frame of that hand
//   22 x uint16 angle               (rad + 4.0) * 8192, the calibrated joint angles
//   3 x int32 position              1e-4 m, the receiver in the transmitter's frame
//   4 x int16 quaternion w x y z    * 32767
//   uint16 CRC-16/CCITT-FALSE       of every byte after the sync
// The parser resynchronises on the sync bytes after noise or a broken frame and counts what
// it skipped. The source moves the pose into the world with the transmitter's mount.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/status.hpp"
#include "glove/source.hpp"
#include "hand/calibration.hpp"
#include "hand/sample.hpp"

namespace pbi::glove {

inline constexpr int kSerialFrameBytes = 73;

std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t n);

// One frame for `sample` (the pose is taken as in the transmitter frame).
std::vector<std::uint8_t> encode_frame(const hand::HandSample& sample);

class FrameParser {
public:
    // Adds bytes; returns the complete, valid frames they finish (pose in the transmitter frame).
    std::vector<hand::HandSample> push(const std::uint8_t* data, std::size_t n);
    long bad_frames() const { return bad_frames_; }      // CRC or hand byte wrong
    long skipped_bytes() const { return skipped_bytes_; }

private:
    std::vector<std::uint8_t> buf_;
    long bad_frames_ = 0, skipped_bytes_ = 0;
};

class SerialGloveSource : public GloveSource {
public:
    // Opens and configures the line (raw, 8N1, `baud`). Error names the device.
    static base::Expected<std::unique_ptr<SerialGloveSource>> open(const std::string& device, int baud,
                                                                   const hand::TransmitterMount& mount,
                                                                   const std::string& user_id);
    ~SerialGloveSource() override;
    // Blocks until a frame arrives; an error when the device closes or stays silent for
    // `silence_timeout_ms`.
    base::Expected<std::optional<TimedSample>> next() override;
    std::string describe() const override { return "serial " + device_; }
    const FrameParser& parser() const { return parser_; }
    int silence_timeout_ms = 2000;

private:
    SerialGloveSource(std::string device, int fd, const hand::TransmitterMount& mount, std::string user_id)
        : device_(std::move(device)), fd_(fd), mount_(mount), user_id_(std::move(user_id)) {}
    std::string device_;
    int fd_ = -1;
    hand::TransmitterMount mount_;
    std::string user_id_;
    FrameParser parser_;
    std::vector<hand::HandSample> ready_;
};

}  // namespace pbi::glove
