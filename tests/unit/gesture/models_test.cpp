#include <gtest/gtest.h>

#include "gesture/models.hpp"

namespace pbi::gesture {
namespace {

using namespace hand;  // the vocabulary the models are made from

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
}  // namespace pbi::gesture
