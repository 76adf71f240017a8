#include "glove/serial.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace pbi::glove {

namespace {

constexpr std::uint8_t kSync0 = 0xA5, kSync1 = 0x5A;

void put16(std::vector<std::uint8_t>& b, std::uint16_t v)
{
    b.push_back(static_cast<std::uint8_t>(v & 0xFF));
    b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put32(std::vector<std::uint8_t>& b, std::uint32_t v)
{
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
}
std::uint16_t get16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get32(const std::uint8_t* p)
{
    return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
           (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

speed_t baud_constant(int baud)
{
    switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return B0;
    }
}

}  // namespace

std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t n)
{
    std::uint16_t crc = 0xFFFF;
    for (std::size_t i = 0; i < n; ++i) {
        crc ^= static_cast<std::uint16_t>(data[i] << 8);
        for (int k = 0; k < 8; ++k) crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021) : static_cast<std::uint16_t>(crc << 1);
    }
    return crc;
}

std::vector<std::uint8_t> encode_frame(const hand::HandSample& s)
{
    std::vector<std::uint8_t> b{kSync0, kSync1};
    b.push_back(s.side == hand::Side::kLeft ? 'L' : 'R');
    put32(b, s.seq);
    for (double a : s.angles) {
        const double v = std::clamp(std::lround((a + 4.0) * 8192.0), 0L, 65535L);
        put16(b, static_cast<std::uint16_t>(v));
    }
    for (int i = 0; i < 3; ++i) {
        put32(b, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(s.wrist.translation()(i) * 1e4))));
    }
    const Eigen::Quaterniond q(s.wrist.linear());
    for (double c : {q.w(), q.x(), q.y(), q.z()}) {
        put16(b, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(std::clamp(c, -1.0, 1.0) * 32767.0))));
    }
    put16(b, crc16_ccitt(b.data() + 2, b.size() - 2));
    return b;
}

std::vector<hand::HandSample> FrameParser::push(const std::uint8_t* data, std::size_t n)
{
    buf_.insert(buf_.end(), data, data + n);
    std::vector<hand::HandSample> out;
    std::size_t i = 0;
    while (buf_.size() - i >= 2) {
        if (buf_[i] != kSync0 || buf_[i + 1] != kSync1) {
            ++i;
            ++skipped_bytes_;
            continue;
        }
        if (buf_.size() - i < static_cast<std::size_t>(kSerialFrameBytes)) break;
        const std::uint8_t* f = buf_.data() + i;
        const std::uint16_t crc = get16(f + kSerialFrameBytes - 2);
        if (crc != crc16_ccitt(f + 2, kSerialFrameBytes - 4) || (f[2] != 'L' && f[2] != 'R')) {
            ++bad_frames_;
            i += 1;  // look for the next sync inside this one
            ++skipped_bytes_;
            continue;
        }
        hand::HandSample s;
        s.side = f[2] == 'L' ? hand::Side::kLeft : hand::Side::kRight;
        s.seq = get32(f + 3);
        const std::uint8_t* p = f + 7;
        for (int j = 0; j < hand::kNumJoints; ++j, p += 2) s.angles[static_cast<size_t>(j)] = get16(p) / 8192.0 - 4.0;
        Eigen::Vector3d pos;
        for (int k = 0; k < 3; ++k, p += 4) pos(k) = static_cast<std::int32_t>(get32(p)) * 1e-4;
        double qv[4];
        for (double& c : qv) {
            c = static_cast<std::int16_t>(get16(p)) / 32767.0;
            p += 2;
        }
        Eigen::Quaterniond q(qv[0], qv[1], qv[2], qv[3]);
        // Quantisation leaves the quaternion a hair off unit length; a grossly wrong one
        // stays wrong so that SampleValidator drops it.
        if (std::abs(q.norm() - 1.0) < 1e-3) q.normalize();
        s.wrist = Eigen::Isometry3d::Identity();
        s.wrist.linear() = q.toRotationMatrix();
        s.wrist.translation() = pos;
        out.push_back(s);
        i += kSerialFrameBytes;
    }
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<long>(i));
    return out;
}

base::Expected<std::unique_ptr<SerialGloveSource>> SerialGloveSource::open(const std::string& device, int baud,
                                                                           const hand::TransmitterMount& mount,
                                                                           const std::string& user_id)
{
    const speed_t speed = baud_constant(baud);
    if (speed == B0) return base::Error(device + ": unsupported baud rate " + std::to_string(baud));
    const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return base::Error(device + ": cannot open the glove's serial line: " + std::strerror(errno));
    termios t{};
    if (tcgetattr(fd, &t) != 0) {
        const std::string e = std::strerror(errno);
        ::close(fd);
        return base::Error(device + ": not a serial line: " + e);
    }
    cfmakeraw(&t);
    cfsetispeed(&t, speed);
    cfsetospeed(&t, speed);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (tcsetattr(fd, TCSANOW, &t) != 0) {
        const std::string e = std::strerror(errno);
        ::close(fd);
        return base::Error(device + ": cannot configure the serial line: " + e);
    }
    return std::unique_ptr<SerialGloveSource>(new SerialGloveSource(device, fd, mount, user_id));
}

SerialGloveSource::~SerialGloveSource()
{
    if (fd_ >= 0) ::close(fd_);
}

base::Expected<std::optional<TimedSample>> SerialGloveSource::next()
{
    while (ready_.empty()) {
        pollfd p{fd_, POLLIN, 0};
        const int r = ::poll(&p, 1, silence_timeout_ms);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) return base::Error(device_ + ": " + std::strerror(errno));
        if (r == 0) return base::Error(device_ + ": no data for " + std::to_string(silence_timeout_ms) + " ms");
        std::uint8_t buf[512];
        const ssize_t n = ::read(fd_, buf, sizeof buf);
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
        if (n < 0 || (n == 0 && (p.revents & (POLLHUP | POLLERR)))) {
            return base::Error(device_ + ": the glove's serial line closed");
        }
        for (hand::HandSample& s : parser_.push(buf, static_cast<std::size_t>(n))) ready_.push_back(std::move(s));
    }
    TimedSample t;
    t.sample = std::move(ready_.front());
    ready_.erase(ready_.begin());
    t.sample.user_id = user_id_;
    t.sample.wrist = mount_.to_world(t.sample.wrist);
    t.offset_ns = -1;
    return std::optional<TimedSample>(std::move(t));
}

}  // namespace pbi::glove
