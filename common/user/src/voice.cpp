#include "user/voice.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace pbi::user {

namespace {

std::string shell_quote(const std::string& s)
{
    std::string out(1, '\'');
    for (char c : s) {
        if (c == '\'') {
            out += "'\\''";
        } else {
            out += c;
        }
    }
    return out + '\'';
}

}  // namespace

Voice::Voice(std::string voice, std::string scratch) : voice_(std::move(voice)), scratch_(std::move(scratch)) {}

base::Expected<std::vector<std::int16_t>> Voice::say(const std::string& text)
{
    if (auto it = cache_.find(text); it != cache_.end()) return it->second;
    std::error_code ec;
    std::filesystem::create_directories(scratch_, ec);
    const std::string base = scratch_ + "/say-" + std::to_string(++files_);
    const std::string wav = base + ".wav", raw = base + ".raw";
    const std::string flite = "flite -voice " + shell_quote(voice_) + " -t " + shell_quote(text) + " -o " +
                              shell_quote(wav) + " 2>/dev/null";
    if (std::system(flite.c_str()) != 0) {
        return base::Error("voice: '" + flite + "' failed (is flite installed, is '" + voice_ + "' a flite voice?)");
    }
    const std::string sox = "sox " + shell_quote(wav) + " -r 16000 -c 1 -b 16 -e signed-integer -t raw " +
                            shell_quote(raw) + " 2>/dev/null";
    if (std::system(sox.c_str()) != 0) return base::Error("voice: '" + sox + "' failed (is sox installed?)");
    std::ifstream in(raw, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::filesystem::remove(wav, ec);
    std::filesystem::remove(raw, ec);
    std::vector<std::int16_t> samples(bytes.size() / 2);
    for (std::size_t i = 0; i < samples.size(); ++i) {  // little endian, as sox writes on this machine
        samples[i] = static_cast<std::int16_t>(static_cast<unsigned char>(bytes[2 * i]) |
                                               (static_cast<unsigned char>(bytes[2 * i + 1]) << 8));
    }
    if (samples.empty()) return base::Error("voice: flite rendered no audio for \"" + text + "\"");
    return cache_.emplace(text, std::move(samples)).first->second;
}

}  // namespace pbi::user
