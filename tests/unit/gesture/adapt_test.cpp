#include <gtest/gtest.h>

#include <random>

#include "gesture/adapt.hpp"
#include "hmm/synth.hpp"

namespace pbi::gesture {
namespace {

// Data of a known model set seen through a per-channel gain and offset: the diagonal
// transform must find them.
TEST(DiagonalAdapt, RecoversAKnownPerChannelGainAndOffset)
{
    std::mt19937_64 rng(21);
    hmm::ModelSet ms = hmm::random_model_set(3, 3, hmm::Topology{.num_states = 3, .self_loop = 0.7}, 2.0, rng);
    for (int s = 0; s < ms.num_states(); ++s) ms.mutable_state(s).vars *= 0.05;
    ms.add_unit_words();
    const Eigen::Vector3d a(1.2, 0.8, 1.0), b(0.3, -0.2, 0.5);
    std::vector<hmm::Sentence> data;
    std::uniform_int_distribution<int> w(0, 2);
    for (int i = 0; i < 20; ++i) {
        std::vector<std::string> labels;
        for (int k = 0; k < 4; ++k) labels.push_back(ms.words()[static_cast<size_t>(w(rng))].name);
        hmm::Sample smp = hmm::sample(ms, labels, rng);
        Eigen::MatrixXd f = smp.sentence.frames;
        for (int c = 0; c < f.cols(); ++c) f.col(c) = a.cwiseProduct(f.col(c)) + b;
        data.push_back(hmm::Sentence{"s", f, labels});
    }
    DiagonalAdaptReport rep;
    auto t = adapt_diagonal(ms, data, {}, &rep);
    ASSERT_TRUE(t.ok()) << t.error().message();
    EXPECT_EQ(rep.sentences_used, 20);
    ASSERT_EQ(t->classes.size(), 1u);
    const Eigen::MatrixXd& W = t->classes[0].w;
    for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(W(d, 1 + d), a(d), 0.03) << d;
        EXPECT_NEAR(W(d, 0), b(d), 0.06) << d;
        for (int e = 0; e < 3; ++e)
            if (e != d) {
                EXPECT_EQ(W(d, 1 + e), 0.0);
            }
    }
    // It is an ordinary transform for common/hmm.
    EXPECT_TRUE(hmm::apply(ms, *t).ok());
}

TEST(DiagonalAdapt, NoAlignableSentenceIsAnError)
{
    std::mt19937_64 rng(1);
    hmm::ModelSet ms = hmm::random_model_set(2, 1, hmm::Topology{.num_states = 3}, 1.0, rng);
    ms.add_unit_words();
    // One frame cannot pass three states.
    std::vector<hmm::Sentence> data{hmm::Sentence{"short", Eigen::MatrixXd::Zero(2, 1), {ms.words()[0].name}}};
    EXPECT_EQ(adapt_diagonal(ms, data).error().message(), "adaptation: none of the 1 sentences could be aligned to its labels");
}

}  // namespace
}  // namespace pbi::gesture
