// Noise for the synthesized speech corpora (pbi-bench-speech, pbi-bench-reflex): the power
// of an utterance's loud frames, and white or pink noise at an SNR below it.
#pragma once

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace pbi::speech::testing {

// Mean power of the 10 ms frames louder than 40 dB (1 if none): the speech an SNR is against.
inline double power_of_loud(const std::vector<int16_t>& s)
{
    double sum = 0;
    size_t n = 0;
    for (size_t f = 0; f + 160 <= s.size(); f += 160) {
        double e = 0;
        for (size_t i = f; i < f + 160; ++i) {
            e += static_cast<double>(s[i]) * s[i];
        }
        if (10 * std::log10(e / 160 + 1) > 40) {
            sum += e;
            n += 160;
        }
    }
    return n ? sum / static_cast<double>(n) : 1.0;
}

// White or pink (Paul Kellet's filter) noise at `snr_db` below `speech_power`.
inline std::vector<double> noise(size_t n, bool pink, double speech_power, double snr_db, std::mt19937& rng)
{
    std::normal_distribution<double> g(0, 1);
    std::vector<double> x(n);
    double b0 = 0, b1 = 0, b2 = 0, b3 = 0, b4 = 0, b5 = 0, b6 = 0;
    for (auto& v : x) {
        const double w = g(rng);
        if (!pink) {
            v = w;
            continue;
        }
        b0 = 0.99886 * b0 + w * 0.0555179;
        b1 = 0.99332 * b1 + w * 0.0750759;
        b2 = 0.96900 * b2 + w * 0.1538520;
        b3 = 0.86650 * b3 + w * 0.3104856;
        b4 = 0.55000 * b4 + w * 0.5329522;
        b5 = -0.7616 * b5 - w * 0.0168980;
        v = b0 + b1 + b2 + b3 + b4 + b5 + b6 + w * 0.5362;
        b6 = w * 0.115926;
    }
    double p = 0;
    for (double v : x) {
        p += v * v;
    }
    p /= static_cast<double>(n);
    const double k = std::sqrt(speech_power / std::pow(10.0, snr_db / 10) / p);
    for (auto& v : x) {
        v *= k;
    }
    return x;
}

// `speech` between `lead` and `tail` samples of silence, in condition `cond`: "clean", or
// "pink<SNR>" / "white<SNR>" (dB, "pink20") noise over the whole, against `speech_power`
// (< 0: the speech's own, power_of_loud).
inline std::vector<int16_t> in_condition(const std::vector<int16_t>& speech, size_t lead, size_t tail,
                                         const std::string& cond, std::mt19937& rng, double speech_power = -1)
{
    std::vector<double> sig(lead + speech.size() + tail, 0.0);
    std::copy(speech.begin(), speech.end(), sig.begin() + static_cast<std::ptrdiff_t>(lead));
    if (cond != "clean") {
        const bool pink = cond.rfind("pink", 0) == 0;
        const double snr = std::stod(cond.substr(pink ? 4 : 5));
        const auto nz = noise(sig.size(), pink, speech_power < 0 ? power_of_loud(speech) : speech_power, snr, rng);
        for (size_t i = 0; i < sig.size(); ++i) {
            sig[i] += nz[i];
        }
    }
    std::vector<int16_t> audio(sig.size());
    for (size_t i = 0; i < sig.size(); ++i) {
        audio[i] = static_cast<int16_t>(std::clamp(std::lround(sig[i]), -32768L, 32767L));
    }
    return audio;
}

}  // namespace pbi::speech::testing
