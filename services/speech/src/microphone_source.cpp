// A live microphone (PulseAudio or ALSA, microphone.hpp), read in 20 ms blocks until
// SIGINT/SIGTERM. The first sample of a block was captured (latency + block length) before
// the read returned. The first open failing is a configuration error (exit 2); once
// recording, a lost source (the sound server or device gone) ends the utterance in progress
// and is opened again every reconnect_s until it is back.
#include <functional>
#include <iostream>

#include <spdlog/spdlog.h>

#include "alsa.hpp"
#include "app/log.hpp"
#include "pulse.hpp"
#include "sources.hpp"

namespace pbi::speech_service::detail {

namespace {

class MicrophoneSource final : public AudioSource {
public:
    using Open = std::function<std::unique_ptr<Microphone>()>;

    // `kind` is "pulse" or "alsa"; `open` connects (throws speech::SpeechError).
    MicrophoneSource(const SpeechConfig& config, std::string kind, const std::string& device, Open open)
        : kind_(std::move(kind)),
          device_(device.empty() ? "(default)" : device),
          name_(stream_name(config, device.empty() ? kind_ : device)),
          reconnect_s_(config.reconnect_s),
          reconnect_(static_cast<int64_t>(config.reconnect_s * 1000)),
          open_(std::move(open)),
          mic_(open_())
    {
        spdlog::info("microphone {} device={}", kind_, device_);
    }

    int fd() const override { return -1; }
    bool ends() const override { return false; }

    Pumped pump(AudioSink& sink) override
    {
        if (!begun_) {
            begun_ = true;
            sink.begin(name_, system_ns());
        }
        if (!mic_) {
            return reopen();
        }
        try {
            mic_->read(block_, kBlock);
        } catch (const speech::SpeechError& e) {
            spdlog::warn("microphone lost {} device={} reason={}; reconnecting every {} s", kind_, device_,
                         app::quoted(e.what()), reconnect_s_);
            mic_.reset();
            away_.clear();
            sink.end(name_);
            return {Pumped::Then::kAgain, reconnect_};
        }
        const int64_t stamp =
            system_ns() - mic_->latency_ns() - static_cast<int64_t>(kBlock) * 1'000'000'000 / speech::kSampleRate;
        sink.audio({name_, {block_, kBlock}, stamp});
        return {};
    }

    void close(AudioSink& sink) override { sink.end(name_); }

    std::string summary(int signal) const override
    {
        return fmt::format("stopped signal={} reconnects={}", signal, reconnects_);
    }

private:
    // One attempt to open the lost microphone.
    Pumped reopen()
    {
        try {
            mic_ = open_();
        } catch (const speech::SpeechError& again) {
            if (away_ != again.what()) {
                away_ = again.what();
                spdlog::info("microphone still away reason={}", app::quoted(away_));
            }
            return {Pumped::Then::kAgain, reconnect_};
        }
        ++reconnects_;
        spdlog::info("microphone back {} device={} reconnects={}", kind_, device_, reconnects_);
        std::cout << "RECONNECTED " << name_ << " count=" << reconnects_ << std::endl;
        return {};
    }

    const std::string kind_;
    const std::string device_;  // as logged
    const std::string name_;
    const double reconnect_s_;                   // as logged
    const std::chrono::milliseconds reconnect_;  // between attempts
    const Open open_;
    std::unique_ptr<Microphone> mic_;  // null while lost
    bool begun_ = false;
    std::string away_;                 // the last reason the reopening failed
    uint64_t reconnects_ = 0;
    int16_t block_[kBlock];
};

}  // namespace

std::unique_ptr<AudioSource> open_pulse(const SpeechConfig& config, const std::string& device, const SourceContext&)
{
    return std::make_unique<MicrophoneSource>(config, "pulse", device, [device] {
        return std::make_unique<PulseSource>(device, "pbi-speech commands");
    });
}

std::unique_ptr<AudioSource> open_alsa(const SpeechConfig& config, const std::string& device, const SourceContext&)
{
    return std::make_unique<MicrophoneSource>(config, "alsa", device, [device] {
        return std::make_unique<AlsaSource>(device.empty() ? "default" : device);
    });
}

}  // namespace pbi::speech_service::detail
