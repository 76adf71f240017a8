// Conversions between the hand library's types and the pbi/glove and pbi/gesture topic
// types (idl/pbi.idl), and the recording format: one GloveSample per line as JSON, exactly
// what `pbi topic echo pbi/glove` prints. No DDS here.
#pragma once

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include <pbi_idl/pbi.h>

#include "hand/sample.hpp"
#include "hand/spotter.hpp"
#include "hmm/status.hpp"

namespace pbi::hand {

msg::GloveSample to_msg(const HandSample& s);
// HAND_BOTH is not a glove: an error naming the field.
hmm::Expected<HandSample> from_msg(const msg::GloveSample& m);
msg::GestureEvent to_msg(const SpottedGesture& g, const std::string& event_id);

// Reads a recording line by line. Errors name the file and line.
class RecordingReader {
public:
    static hmm::Expected<RecordingReader> open(const std::string& path);
    // The next sample; nullopt at the end; an error for a line that is not a GloveSample.
    hmm::Expected<std::optional<HandSample>> next();
    void rewind();

private:
    explicit RecordingReader(std::string path) : path_(std::move(path)), in_(path_) {}
    std::string path_;
    std::ifstream in_;
    int line_ = 0;
};

}  // namespace pbi::hand
