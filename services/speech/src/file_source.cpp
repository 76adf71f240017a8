// A WAV or raw file, or standard input: read in 20 ms blocks through a streambuf whose
// reads also wake on the shutdown fd, stamped from the system clock at the first sample
// plus the sample count, and paced at real time with `realtime`.
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <istream>
#include <optional>
#include <streambuf>

#include <spdlog/spdlog.h>

#include "sources.hpp"
#include "speech/audio.hpp"

namespace pbi::speech_service::detail {

namespace {

// A read-only streambuf on a file descriptor; underflow() polls `fd` and `stop_fd` and
// reports end of file once `stop_fd` is readable. Borrowed fds, not closed here.
class FdStreambuf : public std::streambuf {
public:
    FdStreambuf(int fd, int stop_fd) : fd_(fd), stop_fd_(stop_fd) {}
    bool stopped() const { return stopped_; }

protected:
    int_type underflow() override;

private:
    int fd_;
    int stop_fd_;
    bool stopped_ = false;
    char buf_[8192];
};

FdStreambuf::int_type FdStreambuf::underflow()
{
    if (gptr() < egptr()) {
        return traits_type::to_int_type(*gptr());
    }
    if (stopped_) {
        return traits_type::eof();
    }
    for (;;) {
        pollfd fds[2] = {{fd_, POLLIN, 0}, {stop_fd_, POLLIN, 0}};
        if (::poll(fds, 2, -1) < 0) {
            if (errno == EINTR) {
                continue;
            }
            return traits_type::eof();
        }
        if (fds[1].revents & POLLIN) {
            stopped_ = true;
            return traits_type::eof();
        }
        const ssize_t n = ::read(fd_, buf_, sizeof buf_);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            return traits_type::eof();
        }
        setg(buf_, buf_, buf_ + n);
        return traits_type::to_int_type(*gptr());
    }
}


// The descriptor of `path`, or standard input for "-"; closed with the source.
class InputFd {
public:
    explicit InputFd(const std::string& path)
        : stdin_(path == "-"), fd_(stdin_ ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC))
    {
        if (fd_ < 0) {
            throw speech::SpeechError(path + ": cannot open the audio input");
        }
    }
    ~InputFd()
    {
        if (!stdin_) {
            ::close(fd_);
        }
    }
    InputFd(const InputFd&) = delete;
    InputFd& operator=(const InputFd&) = delete;
    int get() const { return fd_; }

private:
    const bool stdin_;
    const int fd_;
};

class FileSource final : public AudioSource {
public:
    FileSource(const SpeechConfig& config, const std::string& path, int stop_fd)
        : fd_(path),
          buf_(fd_.get(), stop_fd),
          in_(&buf_),
          reader_(in_, path == "-" ? "stdin" : path, speech::parse_audio_format(config.format), config.resample,
                  config.raw_rate),
          name_(stream_name(config, path == "-" ? "stdin" : std::filesystem::path(path).filename().string())),
          realtime_(config.realtime)
    {
        if (reader_.input_rate() != speech::kSampleRate) {
            spdlog::info("resampling input={} rate={} to=16000", path, reader_.input_rate());
        }
    }

    int fd() const override { return -1; }
    bool ends() const override { return true; }

    // Delivers the block read by the last pump (held until it was due) and reads the next.
    Pumped pump(AudioSink& sink) override
    {
        if (held_ > 0) {
            sink.audio({name_, {block_, held_}, held_stamp_});
            held_ = 0;
        }
        if (!steady0_) {
            steady0_ = std::chrono::steady_clock::now();
        }
        const size_t n = reader_.read(block_, kBlock);
        if (n == 0) {
            return {buf_.stopped() ? Pumped::Then::kStopped : Pumped::Then::kEnded, {}};
        }
        if (samples_ == 0) {
            t0_ = system_ns();
            sink.begin(name_, t0_);
        }
        held_stamp_ = t0_ + samples_ * 1'000'000'000 / speech::kSampleRate;
        samples_ += static_cast<int64_t>(n);
        held_ = n;
        if (!realtime_) {
            return {};
        }
        // Paced like a microphone: these samples exist only once they have been "captured".
        const auto due = *steady0_ + std::chrono::nanoseconds(samples_ * 1'000'000'000 / speech::kSampleRate);
        return {Pumped::Then::kAgain, std::max(std::chrono::nanoseconds(0), due - std::chrono::steady_clock::now())};
    }

    void close(AudioSink& sink) override { sink.end(name_); }

    std::string summary(int signal) const override
    {
        return fmt::format("end of input source={} seconds={:.2f}{}", name_,
                           static_cast<double>(samples_) / speech::kSampleRate,
                           signal != 0 ? " signal=" + std::to_string(signal) : "");
    }

private:
    InputFd fd_;
    FdStreambuf buf_;
    std::istream in_;
    speech::PcmReader reader_;
    const std::string name_;
    const bool realtime_;
    std::optional<std::chrono::steady_clock::time_point> steady0_;  // the first pump
    int64_t t0_ = 0;       // system clock at the first sample, ns
    int64_t samples_ = 0;  // read so far
    int16_t block_[kBlock];
    size_t held_ = 0;        // samples in block_ not yet delivered
    int64_t held_stamp_ = 0;
};

}  // namespace

std::unique_ptr<AudioSource> open_file(const SpeechConfig& config, const std::string& path,
                                       const SourceContext& context)
{
    return std::make_unique<FileSource>(config, path, context.stop_fd);
}

}  // namespace pbi::speech_service::detail
