// Test speech made at test time: flite (or espeak-ng) renders text, sox makes it 16 kHz
// mono 16-bit raw. Utterances with known word spans are built from words rendered one at
// a time, trimmed to their loud part and joined with fixed gaps, so the true span of
// every word is known to the sample. Header-only; used by the unit, integration and
// benchmark code.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pbi::speech::testing {

inline std::string shell_quote(const std::string& s)
{
    std::string out(1, '\'');
    for (char c : s) {
        if (c == '\'') {
            out.append("'\\''");
        } else {
            out.push_back(c);
        }
    }
    out.push_back('\'');
    return out;
}

inline std::vector<int16_t> read_raw(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<int16_t> s(bytes.size() / 2);
    for (size_t i = 0; i < s.size(); ++i) {
        s[i] = static_cast<int16_t>(static_cast<unsigned char>(bytes[2 * i]) |
                                    (static_cast<unsigned char>(bytes[2 * i + 1]) << 8));
    }
    return s;
}

inline void write_raw(const std::string& path, const std::vector<int16_t>& s)
{
    std::ofstream out(path, std::ios::binary);
    for (int16_t v : s) {
        const char b[2] = {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff)};
        out.write(b, 2);
    }
}

// A scratch directory unique to this process.
inline std::filesystem::path scratch_dir()
{
    auto dir = std::filesystem::temp_directory_path() / ("pbi-speech-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir;
}

// Renders `text` with `voice`: "slt", "rms", "awb", "kal16" (flite) or "espeak:<voice>"
// (espeak-ng). `sox_effects` are appended to the sox command (e.g. noise mixing is done
// elsewhere; "tempo 1.1" works). Throws std::runtime_error if a tool fails.
inline std::vector<int16_t> synthesize(const std::string& text, const std::string& voice = "slt",
                                       const std::string& sox_effects = "")
{
    static int counter = 0;
    const auto dir = scratch_dir();
    std::string stem = std::to_string(counter++);
    stem.insert(0, 1, 's');
    const std::string wav = (dir / stem).string() + ".wav";
    const std::string raw = (dir / stem).string() + ".raw";
    std::string cmd;
    if (voice.rfind("espeak:", 0) == 0) {
        cmd = "espeak-ng -v " + shell_quote(voice.substr(7)) + " -w " + shell_quote(wav) + " " + shell_quote(text);
    } else {
        cmd = "flite -voice " + shell_quote(voice) + " -t " + shell_quote(text) + " -o " + shell_quote(wav);
    }
    if (std::system((cmd + " >/dev/null 2>&1").c_str()) != 0) {
        throw std::runtime_error("synthesis failed: " + cmd);
    }
    const std::string sox = "sox " + shell_quote(wav) + " -r 16000 -c 1 -b 16 -e signed-integer -t raw " +
                            shell_quote(raw) + " " + sox_effects + " >/dev/null 2>&1";
    if (std::system(sox.c_str()) != 0) {
        throw std::runtime_error("sox failed: " + sox);
    }
    auto s = read_raw(raw);
    std::filesystem::remove(wav);
    std::filesystem::remove(raw);
    return s;
}

// First and one-past-last sample of the 10 ms frames louder than `db` (energy as in
// EnergyVad, computed here independently); {0, 0} if none.
inline std::pair<size_t, size_t> loud_span(const std::vector<int16_t>& s, double db = 40.0)
{
    size_t first = s.size(), last = 0;
    for (size_t f = 0; f + 160 <= s.size(); f += 160) {
        double sum = 0;
        for (size_t i = f; i < f + 160; ++i) {
            sum += static_cast<double>(s[i]) * s[i];
        }
        if (10.0 * std::log10(sum / 160 + 1) > db) {
            first = std::min(first, f);
            last = f + 160;
        }
    }
    return first < last ? std::pair{first, last} : std::pair<size_t, size_t>{0, 0};
}

struct Span {
    std::string word;
    size_t start = 0;  // samples from the start of the buffer
    size_t end = 0;
};

// Appends `words` rendered one by one and trimmed, `gap` samples of silence between them;
// records each word's true span (offset by what `out` held before).
inline std::vector<Span> append_words(std::vector<int16_t>& out, const std::vector<std::string>& words,
                                      const std::string& voice = "slt", size_t gap = 1200)
{
    std::vector<Span> spans;
    for (size_t k = 0; k < words.size(); ++k) {
        if (k > 0) {
            out.insert(out.end(), gap, 0);
        }
        const auto w = synthesize(words[k], voice);
        const auto [a, b] = loud_span(w);
        spans.push_back({words[k], out.size(), out.size() + (b - a)});
        out.insert(out.end(), w.begin() + static_cast<std::ptrdiff_t>(a), w.begin() + static_cast<std::ptrdiff_t>(b));
    }
    return spans;
}

inline void append_silence(std::vector<int16_t>& out, double seconds)
{
    out.insert(out.end(), static_cast<size_t>(seconds * 16000), 0);
}

}  // namespace pbi::speech::testing
