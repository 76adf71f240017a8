#include "pulse.hpp"

#include <pulse/error.h>
#include <pulse/simple.h>

#include "speech/recognizer.hpp"

namespace pbi::speech_service {

struct PulseSource::Impl {
    pa_simple* pa = nullptr;
};

PulseSource::PulseSource(const std::string& device, const std::string& stream_name)
    : device_(device), impl_(std::make_unique<Impl>())
{
    pa_sample_spec spec{};
    spec.format = PA_SAMPLE_S16LE;
    spec.rate = speech::kSampleRate;
    spec.channels = 1;
    // Fragments of 20 ms keep the delay to the event short.
    pa_buffer_attr attr{};
    attr.maxlength = static_cast<uint32_t>(-1);
    attr.fragsize = static_cast<uint32_t>(speech::kSampleRate / 50 * 2);
    int error = 0;
    impl_->pa = pa_simple_new(nullptr, "pbi-speech", PA_STREAM_RECORD, device.empty() ? nullptr : device.c_str(),
                              stream_name.c_str(), &spec, nullptr, &attr, &error);
    if (impl_->pa == nullptr) {
        throw speech::SpeechError("PulseAudio source '" + (device.empty() ? std::string("(default)") : device) +
                                  "': " + pa_strerror(error));
    }
}

PulseSource::~PulseSource()
{
    if (impl_->pa != nullptr) {
        pa_simple_free(impl_->pa);
    }
}

void PulseSource::read(int16_t* out, size_t count)
{
    int error = 0;
    if (pa_simple_read(impl_->pa, out, count * sizeof(int16_t), &error) < 0) {
        throw speech::SpeechError("PulseAudio source '" + device_ + "': read failed: " + pa_strerror(error));
    }
}

int64_t PulseSource::latency_ns()
{
    int error = 0;
    const pa_usec_t us = pa_simple_get_latency(impl_->pa, &error);
    return us == static_cast<pa_usec_t>(-1) ? 0 : static_cast<int64_t>(us) * 1000;
}

}  // namespace pbi::speech_service
