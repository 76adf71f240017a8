#include <gtest/gtest.h>

#include "hmm/score.hpp"

namespace pbi::hmm {
namespace {

TEST(Score, CountsLikeHResultsByHand) {
  Scorer sc;
  sc.add({"A", "B", "C", "D"}, {"A", "X", "C", "D", "E"});  // H3 S1 I1
  sc.add({"A", "B"}, {"B"});                                // H1 D1
  sc.add({"C"}, {"C"});                                     // H1, sentence correct
  const ScoreResult r = sc.result();
  EXPECT_EQ(r.n, 7);
  EXPECT_EQ(r.hits, 5);
  EXPECT_EQ(r.substitutions, 1);
  EXPECT_EQ(r.deletions, 1);
  EXPECT_EQ(r.insertions, 1);
  EXPECT_NEAR(r.percent_correct(), 100.0 * 5 / 7, 1e-12);
  EXPECT_NEAR(r.percent_accuracy(), 100.0 * 4 / 7, 1e-12);
  EXPECT_EQ(r.sentences, 3);
  EXPECT_EQ(r.sentences_correct, 1);
  ASSERT_EQ(r.labels, (std::vector<std::string>{"A", "B", "C", "D", "E", "X"}));
  const int del = 6, ins = 6;
  EXPECT_EQ(r.confusion(0, 0), 1);    // A as A (the second A was deleted)
  EXPECT_EQ(r.confusion(1, 5), 1);    // B as X
  EXPECT_EQ(r.confusion(1, 1), 1);    // B as B
  EXPECT_EQ(r.confusion(0, del), 1);  // A deleted
  EXPECT_EQ(r.confusion(ins, 4), 1);  // E inserted
  EXPECT_EQ(r.confusion.sum(), 5 + 1 + 1 + 1);
  const std::string rep = r.report();
  EXPECT_NE(rep.find("WORD: %Corr=71.43, Acc=57.14 [H=5, D=1, S=1, I=1, N=7]"), std::string::npos) << rep;
  EXPECT_NE(rep.find("SENT: %Correct=33.33 [H=1, S=2, N=3]"), std::string::npos) << rep;
}

TEST(Score, PrefersSubstitutionOverDeletionPlusInsertion) {
  // HTK costs: S=10 < D+I=14, so "A B" vs "A C" is one substitution.
  Scorer sc;
  sc.add({"A", "B"}, {"A", "C"});
  const ScoreResult r = sc.result();
  EXPECT_EQ(r.substitutions, 1);
  EXPECT_EQ(r.deletions + r.insertions, 0);
  Scorer empty;
  empty.add({"A", "B"}, {});
  EXPECT_EQ(empty.result().deletions, 2);
  EXPECT_DOUBLE_EQ(empty.result().percent_accuracy(), 0.0);
}

}  // namespace
}  // namespace pbi::hmm
