#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include <pbi_idl/pbi_reflect.hpp>

#include "glove/recording.hpp"
#include "hand/msg.hpp"

namespace pbi::glove {
namespace {

hand::HandSample sample()
{
    hand::HandSample s;
    s.side = hand::Side::kLeft;
    s.user_id = "ann";
    return s;
}

TEST(Msg, RecordingReadsEchoLinesAndNamesABadLine)
{
    const std::string path = ::testing::TempDir() + "/glove_recording.jsonl";
    {
        std::ofstream f(path);
        f << msg::to_json(hand::to_msg(sample())).dump() << "\n\n# comment\n";
        f << "{\"hand\":\"HAND_RIGHT\",\"bogus\":1}\n";
    }
    auto r = RecordingReader::open(path);
    ASSERT_TRUE(r.ok());
    auto first = r->next();
    ASSERT_TRUE(first.ok() && first->has_value());
    EXPECT_EQ((*first)->user_id, "ann");
    auto second = r->next();
    ASSERT_FALSE(second.ok());
    EXPECT_EQ(second.error().message().rfind(path + ":4: unknown field 'bogus'", 0), 0u) << second.error().message();
    EXPECT_FALSE(RecordingReader::open(path + ".missing").ok());
    std::remove(path.c_str());
}

}  // namespace
}  // namespace pbi::glove
