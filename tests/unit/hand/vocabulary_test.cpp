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

TEST(Vocabulary, ModelsHaveEveryWordAndAreValid)
{
    const hmm::ModelSet ms = make_models();
    ASSERT_TRUE(ms.validate().ok()) << ms.validate().error().message();
    EXPECT_EQ(ms.dim(), 44);
    for (const GestureDef& g : vocabulary()) EXPECT_GE(ms.find_word(g.symbol), 0) << g.symbol;
    const hmm::Unit& sp = ms.units()[static_cast<size_t>(ms.find_unit("sp"))];
    EXPECT_EQ(sp.num_states(), 1);
    EXPECT_GT(sp.trans(0, 2), 0.0) << "sp is a tee unit";
    // The first unit of a waive has a skippable preparation state.
    const hmm::Unit& w = ms.units()[static_cast<size_t>(ms.find_unit("wvf1"))];
    EXPECT_GT(w.trans(0, 1), 0.0);
    EXPECT_GT(w.trans(0, 2), 0.0);
    EXPECT_TRUE(check_models(ms, "m.hmm").ok());
    EXPECT_NE(dictionary_text().find("WVF wvf1 wvf2 sp\n"), std::string::npos);
}

TEST(Vocabulary, ModelsWithoutAGestureAreRefusedByName)
{
    hmm::ModelSet ms(44);
    ms.add_unit("pti", hmm::Topology{});
    ASSERT_TRUE(ms.add_word("PTI", {"pti"}).ok());
    const hmm::Status s = check_models(ms, "old.hmm");
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().message().rfind("old.hmm: gesture model set has no word 'PTL'", 0), 0u) << s.error().message();
}

}  // namespace
}  // namespace pbi::hand
