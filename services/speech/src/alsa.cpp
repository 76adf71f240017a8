#include "alsa.hpp"

#include <alsa/asoundlib.h>

#include <chrono>
#include <thread>

#include "speech/recognizer.hpp"

namespace pbi::speech_service {

struct AlsaSource::Impl {
    snd_pcm_t* pcm = nullptr;
};

AlsaSource::AlsaSource(const std::string& device) : device_(device), impl_(std::make_unique<Impl>())
{
    int err = snd_pcm_open(&impl_->pcm, device_.c_str(), SND_PCM_STREAM_CAPTURE, 0);
    if (err < 0) {
        impl_->pcm = nullptr;
        throw speech::SpeechError("ALSA device '" + device_ + "': cannot open for capture: " + snd_strerror(err));
    }
    // 100 ms of buffer; resampling by ALSA's plug layer where the PCM has one.
    err = snd_pcm_set_params(impl_->pcm, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 1,
                             speech::kSampleRate, 1, 100'000);
    if (err < 0) {
        snd_pcm_close(impl_->pcm);
        impl_->pcm = nullptr;
        throw speech::SpeechError("ALSA device '" + device_ + "': cannot record 16 kHz mono S16_LE: " +
                                  snd_strerror(err) + " (a 'plughw:' or 'default' device converts)");
    }
}

AlsaSource::~AlsaSource()
{
    if (impl_->pcm != nullptr) {
        snd_pcm_close(impl_->pcm);
    }
}

void AlsaSource::read(int16_t* out, size_t count)
{
    size_t got = 0;
    int empty = 0;
    while (got < count) {
        const snd_pcm_sframes_t n = snd_pcm_readi(impl_->pcm, out + got, count - got);
        if (n > 0) {
            got += static_cast<size_t>(n);
            empty = 0;
            continue;
        }
        if (n == 0) {
            // Nothing (a file-backed PCM at its end): wait a block, do not spin.
            if (++empty > 500) {
                throw speech::SpeechError("ALSA device '" + device_ + "': no samples for 10 s");
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            continue;
        }
        // Overrun (-EPIPE) or suspend (-ESTRPIPE): recover and go on; anything else is lost.
        const int err = snd_pcm_recover(impl_->pcm, static_cast<int>(n), 1);
        if (err < 0) {
            throw speech::SpeechError("ALSA device '" + device_ + "': read failed: " + snd_strerror(static_cast<int>(n)));
        }
    }
}

int64_t AlsaSource::latency_ns()
{
    snd_pcm_sframes_t frames = 0;
    if (snd_pcm_delay(impl_->pcm, &frames) < 0 || frames < 0) {
        return 0;
    }
    return static_cast<int64_t>(frames) * 1'000'000'000 / speech::kSampleRate;
}

}  // namespace pbi::speech_service
