// The glove recording format: one GloveSample per line as JSON, exactly what
// `pbi topic echo pbi/glove` prints (blank lines and lines starting with '#' are skipped).
#pragma once

#include <fstream>
#include <optional>
#include <string>

#include "base/status.hpp"
#include "hand/sample.hpp"

namespace pbi::glove {

// Reads a recording line by line. Errors name the file and line.
class RecordingReader {
public:
    static base::Expected<RecordingReader> open(const std::string& path);
    // The next sample; nullopt at the end; an error for a line that is not a GloveSample.
    base::Expected<std::optional<hand::HandSample>> next();
    void rewind();

private:
    explicit RecordingReader(std::string path) : path_(std::move(path)), in_(path_) {}
    std::string path_;
    std::ifstream in_;
    int line_ = 0;
};

}  // namespace pbi::glove
