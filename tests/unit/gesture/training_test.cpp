// The training defaults (thesis 4.2.3, with what the NATOPS bench and the held-out users of
// pbi-bench-gesture --validation taught; tests/bench/gesture/README.md).
#include <gtest/gtest.h>

#include "gesture/training.hpp"
#include "hand/vocabulary.hpp"

namespace pbi::gesture {
namespace {

const hmm::Unit& unit(const hmm::ModelSet& ms, const char* name)
{
    const int i = ms.find_unit(name);
    EXPECT_GE(i, 0) << name;
    return ms.units()[static_cast<size_t>(i)];
}

TEST(Training, ShapeSetsTheStatesOfPosturesAndStrokes)
{
    const hmm::ModelSet d = make_models();
    EXPECT_EQ(unit(d, "pti").num_states(), 3);
    EXPECT_EQ(unit(d, "gbg").num_states(), 3);
    EXPECT_EQ(unit(d, "wvf1").num_states(), 6) << "5 stroke states and the skippable preparation";
    EXPECT_EQ(unit(d, "wvf2").num_states(), 5);
    EXPECT_EQ(unit(d, "tno2").num_states(), 5);
    const hmm::ModelSet m = make_models(ModelShape{.static_states = 4, .stroke_states = 6});
    ASSERT_TRUE(m.validate().ok()) << m.validate().error().message();
    EXPECT_EQ(unit(m, "gpc").num_states(), 4);
    EXPECT_EQ(unit(m, "tni1").num_states(), 7);
    EXPECT_EQ(unit(m, "tni2").num_states(), 6);
    EXPECT_EQ(unit(m, "sp").num_states(), 1) << "the tee unit stays one state";
}

TEST(Training, VarianceFloorIsTheChosenFractionOfEachChannelsVariance)
{
    EXPECT_DOUBLE_EQ(TrainPlan{}.var_floor, 0.1) << "chosen on held-out users (README)";
    CorpusOptions co;
    co.users = 1;
    co.sentences = 6;
    co.bootstrap = 22;  // two isolated recordings of every word and of garbage
    int isolated = 0;
    const std::vector<hmm::Sentence> corpus = make_corpus(co, &isolated);
    ASSERT_GT(isolated, 0);
    // The floor comes from the isolated recordings the models are bootstrapped on: the
    // variance of every channel over all their frames, computed here in two passes.
    const std::vector<hmm::Sentence> iso(corpus.begin(), corpus.begin() + isolated);
    long n = 0;
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(kFeatureDim);
    for (const auto& s : iso) sum += s.frames.rowwise().sum(), n += s.frames.cols();
    const Eigen::VectorXd mean = sum / static_cast<double>(n);
    Eigen::VectorXd var = Eigen::VectorXd::Zero(kFeatureDim);
    for (const auto& s : iso) var += (s.frames.colwise() - mean).array().square().rowwise().sum().matrix();
    var /= static_cast<double>(n);

    for (const double fraction : {0.01, 0.1}) {
        TrainPlan plan;
        plan.var_floor = fraction;
        plan.bootstrap = isolated;
        plan.iterations = 1;
        plan.bootstrap_iterations = 1;
        plan.final_mixtures = 1;
        plan.threads = 1;
        auto ms = train_models(corpus, plan);
        ASSERT_TRUE(ms) << ms.error().message();
        ASSERT_EQ(ms->var_floor().size(), kFeatureDim);
        for (int d = 0; d < kFeatureDim; ++d) {
            EXPECT_NEAR(ms->var_floor()(d), std::max(fraction * var(d), 1e-6), 1e-9 * var(d) + 1e-15) << "channel " << d;
        }
        for (const hmm::Unit& u : ms->units()) {
            for (const hmm::State& st : u.states) {
                for (int m = 0; m < st.num_mixtures(); ++m) {
                    for (int d = 0; d < kFeatureDim; ++d) {
                        EXPECT_GE(st.vars(d, m), ms->var_floor()(d) * (1 - 1e-12)) << u.name << " channel " << d;
                    }
                }
            }
        }
    }
}

}  // namespace
}  // namespace pbi::gesture
