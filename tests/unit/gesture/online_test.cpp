#include <gtest/gtest.h>

#include "gesture/online.hpp"
#include "gesture/training.hpp"
#include "hmm/io.hpp"
#include "hmm/recognizer.hpp"

namespace pbi::gesture {
namespace {

using namespace hand;  // the simulated users

TEST(OnlineAdaptation, ItsOwnTranscriptsMakeTheModelsFitANewUserBetter)
{
    auto base = hmm::load_models(std::string(PBI_SOURCE_DIR) + "/deploy/models/gesture.hmm");
    ASSERT_TRUE(base.ok()) << base.error().message();
    UserProfile user = UserProfile::random("newcomer", 4711);
    for (double& g : user.gain) g *= 1.15;  // a glove that reads high everywhere
    OnlineAdaptation::Options o;
    o.chunk_frames = 900;
    OnlineAdaptation online(*base, o);
    std::shared_ptr<const hmm::ModelSet> adapted;
    for (int i = 0; i < 8; ++i) {
        const SimulatedSentence s = simulate_sentence(user, Side::kRight, {}, 300 + static_cast<std::uint64_t>(i));
        for (const auto& r : s.readings)
            if (auto m = online.add(Side::kRight, r.angles)) adapted = m;
    }
    ASSERT_NE(adapted, nullptr);
    EXPECT_GE(online.updates(), 2);
    EXPECT_GE(online.last_transcript().size(), 3u);
    // Held-out sentences of the same user, aligned to their true labels.
    double before = 0, after = 0;
    for (int i = 0; i < 4; ++i) {
        const hmm::Sentence s = to_sentence(simulate_sentence(user, Side::kRight, {}, 900 + static_cast<std::uint64_t>(i)), "held-out");
        before += hmm::force_align(*base, s.labels, s.frames)->log_likelihood;
        after += hmm::force_align(*adapted, s.labels, s.frames)->log_likelihood;
    }
    EXPECT_GT(after, before);
}

}  // namespace
}  // namespace pbi::gesture
