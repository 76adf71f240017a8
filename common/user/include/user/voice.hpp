// The simulated person's voice: text rendered by flite (a Debian package) and turned into
// 16 kHz mono 16-bit samples by sox, the format pbi-speech decodes.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "base/status.hpp"

namespace pbi::user {

class Voice {
public:
    // `voice` is a flite voice (slt, rms, awb, kal16); `scratch` a directory for the files.
    Voice(std::string voice, std::string scratch);
    // The samples of `text`, rendered once and then cached. An error names the command that
    // failed (flite or sox missing, an unknown voice).
    base::Expected<std::vector<std::int16_t>> say(const std::string& text);

private:
    std::string voice_, scratch_;
    std::map<std::string, std::vector<std::int16_t>> cache_;
    int files_ = 0;
};

}  // namespace pbi::user
