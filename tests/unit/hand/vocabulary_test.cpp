#include <gtest/gtest.h>

#include "hand/vocabulary.hpp"

namespace pbi::hand {
namespace {

TEST(Vocabulary, IsTable2)
{
    const auto& v = vocabulary();
    ASSERT_EQ(v.size(), 11u);
    auto units = [](const char* s) { return find_gesture(s)->units; };
    EXPECT_EQ(units("PTI"), (std::vector<std::string>{"pti"}));
    EXPECT_EQ(units("GPC"), (std::vector<std::string>{"gpc"}));
    EXPECT_EQ(units("WVF"), (std::vector<std::string>{"wvf1", "wvf2", "sp"}));
    EXPECT_EQ(units("WVB"), (std::vector<std::string>{"wvb1", "wvb2", "sp"}));
    EXPECT_EQ(units("TNO"), (std::vector<std::string>{"tno1", "tno2"}));
    EXPECT_EQ(units("TNI"), (std::vector<std::string>{"tni1", "tni2"}));
    EXPECT_EQ(units("OPN"), (std::vector<std::string>{"opn", "sp"}));
    EXPECT_EQ(units("GBG"), (std::vector<std::string>{"gbg"}));
    EXPECT_EQ(find_gesture("XYZ"), nullptr);
    EXPECT_EQ(gesture_symbols().size(), 10u);
    EXPECT_EQ(class_name(find_gesture("TNO")->cls), "Turn");
}

}  // namespace
}  // namespace pbi::hand
