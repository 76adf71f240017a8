#include "glove/recording.hpp"

#include <pbi_idl/pbi_reflect.hpp>

#include "hand/msg.hpp"

namespace pbi::glove {

base::Expected<RecordingReader> RecordingReader::open(const std::string& path)
{
    RecordingReader r(path);
    if (!r.in_) return base::Error(path + ": cannot open the glove recording");
    return r;
}

void RecordingReader::rewind()
{
    in_.clear();
    in_.seekg(0);
    line_ = 0;
}

base::Expected<std::optional<hand::HandSample>> RecordingReader::next()
{
    std::string text;
    while (std::getline(in_, text)) {
        ++line_;
        if (text.find_first_not_of(" \t\r") == std::string::npos || text[0] == '#') continue;
        const std::string where = path_ + ":" + std::to_string(line_) + ": ";
        msg::GloveSample m;
        try {
            msg::from_json(nlohmann::ordered_json::parse(text), m, "");
        } catch (const std::exception& e) {
            return base::Error(where + e.what());
        }
        auto s = hand::from_msg(m);
        if (!s) return base::Error(where + s.error().message());
        return std::optional<hand::HandSample>(std::move(*s));
    }
    return std::optional<hand::HandSample>();
}

}  // namespace pbi::glove
