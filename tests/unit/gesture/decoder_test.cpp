#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "gesture/decoder.hpp"
#include "hmm/recognizer.hpp"
#include "hmm/synth.hpp"

namespace pbi::gesture {
namespace {

hmm::ModelSet models(std::mt19937_64& rng, double spread)
{
    hmm::ModelSet ms = hmm::random_model_set(4, 4, hmm::Topology{.num_states = 3, .self_loop = 0.7}, spread, rng);
    ms.add_unit("sp", hmm::Topology{.num_states = 1, .self_loop = 0.3, .tee = 0.4});
    EXPECT_TRUE(ms.add_word("W", {"u0", "u1", "sp"}).ok());  // a word ending in a tee unit
    return ms;
}

std::vector<std::string> names(const std::vector<hmm::RecognisedWord>& w)
{
    std::vector<std::string> n;
    for (const auto& x : w) n.push_back(x.name + "@" + std::to_string(x.start) + "-" + std::to_string(x.end));
    return n;
}

// With a margin no hypothesis gap can meet, a word is decided early only when every token
// agrees on it (common/hmm's rule), so what is decided early and what finish() gives add up
// to the best path, and that is common/hmm's (an independent implementation of the search).
TEST(SpottingDecoder, BestPathEqualsHmmRecognizer)
{
    std::mt19937_64 rng(17);
    const hmm::ModelSet ms = models(rng, 0.8);
    auto net = hmm::Network::word_loop(ms);
    ASSERT_TRUE(net.ok());
    std::uniform_int_distribution<int> pick(0, static_cast<int>(ms.words().size()) - 1);
    for (double penalty : {0.0, -3.0}) {
        for (int trial = 0; trial < 10; ++trial) {
            std::vector<std::string> labels;
            for (int k = 0; k < 5; ++k) labels.push_back(ms.words()[static_cast<size_t>(pick(rng))].name);
            const hmm::Sample s = hmm::sample(ms, labels, rng);
            hmm::RecognizerOptions ro;
            ro.beam = 0;
            ro.word_insertion_penalty = penalty;
            auto want = hmm::recognise(ms, *net, s.sentence.frames, ro);
            ASSERT_TRUE(want.ok());
            auto d = SpottingDecoder::create(ms, DecoderOptions{.beam = 1e9, .margin = 1e9, .word_insertion_penalty = penalty,
                                                                .garbage = "none"});
            ASSERT_TRUE(d.ok());
            std::vector<hmm::RecognisedWord> got;
            for (int t = 0; t < s.sentence.frames.cols(); ++t) {
                auto early = d->push(s.sentence.frames.col(t));
                ASSERT_TRUE(early.ok());
                got.insert(got.end(), early->begin(), early->end());
            }
            for (const auto& w : d->finish()) got.push_back(w);
            // The same words; an early decision takes the best token's end of a word that
            // the tokens agree on, so a boundary may differ by a frame or two.
            ASSERT_EQ(got.size(), want->size()) << "penalty " << penalty << " trial " << trial << ": "
                                                << ::testing::PrintToString(names(got)) << " vs "
                                                << ::testing::PrintToString(names(*want));
            for (size_t i = 0; i < got.size(); ++i) {
                EXPECT_EQ(got[i].name, (*want)[i].name);
                EXPECT_LE(std::abs(got[i].end - (*want)[i].end), 3) << names(got)[i] << " vs " << names(*want)[i];
            }
        }
    }
}

// Well separated words are decided while the sentence goes on, each once, in order, and
// garbage never.
TEST(SpottingDecoder, DecidesEarlyOnceEachAndNeverGarbage)
{
    std::mt19937_64 rng(5);
    const hmm::ModelSet ms = models(rng, 6.0);
    const std::vector<std::string> labels = {"u0", "u2", "u3", "u2", "u1"};
    const hmm::Sample s = hmm::sample(ms, labels, rng);
    auto d = SpottingDecoder::create(ms, DecoderOptions{.beam = 300, .margin = 5, .word_insertion_penalty = 0, .garbage = "u2"});
    ASSERT_TRUE(d.ok());
    std::vector<std::string> got;
    int decided_before_end = 0;
    for (int t = 0; t < s.sentence.frames.cols(); ++t) {
        auto decided = d->push(s.sentence.frames.col(t));
        ASSERT_TRUE(decided.ok());
        for (const auto& w : decided.value()) {
            got.push_back(w.name);
            ++decided_before_end;
            EXPECT_LT(w.end, t + 1);
        }
    }
    for (const auto& w : d->finish()) got.push_back(w.name);
    EXPECT_EQ(got, (std::vector<std::string>{"u0", "u3", "u1"}));
    EXPECT_GE(decided_before_end, 2);
    EXPECT_FALSE(d->push(Eigen::VectorXd::Zero(3)).ok());
}

}  // namespace
}  // namespace pbi::gesture
