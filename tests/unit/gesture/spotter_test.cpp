// The spotter on the committed models (deploy/models/gesture.hmm) and a simulated user who
// was not one of the training users. These tests check the pipeline and the parameters on a
// user the unadapted models get right; how often they get users right is what
// pbi-bench-gesture measures (a two-cycle waive is sometimes heard as one long one).
#include <gtest/gtest.h>

#include "gesture/models.hpp"
#include "gesture/spotter.hpp"
#include "hand/script.hpp"
#include "hmm/io.hpp"

namespace pbi::gesture {
namespace {

using namespace hand;  // scripts, samples and the simulated users

const hmm::ModelSet& models()
{
    static const hmm::ModelSet m = [] {
        auto r = hmm::load_models(std::string(PBI_SOURCE_DIR) + "/deploy/models/gesture.hmm");
        if (!r) throw std::runtime_error(r.error().message());
        return std::move(*r);
    }();
    return m;
}

std::vector<SpottedGesture> spot(const ScriptRun& run, const SpotterOptions& o = {})
{
    auto s = GestureSpotter::create(models(), o);
    EXPECT_TRUE(s.ok());
    std::vector<SpottedGesture> out;
    for (int k = 0; k < run.frames(); ++k) {
        for (int h = 0; h < 2; ++h) {
            HandSample x;
            x.side = h == 0 ? Side::kLeft : Side::kRight;
            x.stamp_ns = 1'000'000'000'000 + static_cast<std::int64_t>(k) * 16'666'667;
            x.seq = static_cast<std::uint32_t>(k);
            x.angles = run.readings[static_cast<size_t>(h)][static_cast<size_t>(k)].angles;
            x.wrist = run.readings[static_cast<size_t>(h)][static_cast<size_t>(k)].wrist;
            for (auto& g : (*s)->push(x)) out.push_back(std::move(g));
        }
    }
    for (auto& g : (*s)->finish()) out.push_back(std::move(g));
    return out;
}

TEST(Spotter, FindsTheScriptedGesturesWithTheirParameters)
{
    auto steps = parse_script({"pause 0.5", "right PTI at 2.0 1.5 hold 1.0", "pause 1.0", "right WVF cycles 2", "pause 1.0",
                               "both PTI at 1.0 0.5 and 3.0 2.0 hold 1.0", "pause 1.0", "right TNO cycles 2", "pause 1.0",
                               "left GPC hold 0.8", "pause 1.0", "both GPW hold 0.8", "pause 1.0"});
    ASSERT_TRUE(steps.ok());
    SimulatedWorld world;
    world.configured.position = Eigen::Vector3d(-0.5, -1.5, 0.9);
    const ScriptRun run = perform_script(UserProfile::random("tester", 78), *steps, world, 78);
    const auto got = spot(run);
    std::vector<std::string> symbols;
    for (const auto& g : got) symbols.push_back(g.symbol);
    ASSERT_EQ(symbols, (std::vector<std::string>{"PTI", "WVF", "WVF", "PT2", "TNO", "TNO", "GPC", "GP2"}));
    const Param* t = got[0].param("target");
    ASSERT_NE(t, nullptr);
    EXPECT_LT((t->points[0] - Eigen::Vector3d(2.0, 1.5, 0)).norm(), 0.2);
    EXPECT_EQ(got[0].hands, Hands::kRight);
    EXPECT_EQ(got[0].param("class")->word, "Point");
    EXPECT_EQ(got[1].param("direction")->word, "forward");
    EXPECT_GT(got[1].param("speed")->values[0], 0.05);
    EXPECT_EQ(got[3].hands, Hands::kBoth);
    const Param* corners = got[3].param("corners");
    ASSERT_NE(corners, nullptr);
    EXPECT_LT((corners->points[0] - Eigen::Vector3d(1.0, 0.5, 0)).norm(), 0.2);
    EXPECT_LT((corners->points[1] - Eigen::Vector3d(3.0, 2.0, 0)).norm(), 0.3);
    EXPECT_EQ(got[4].param("direction")->word, "clockwise");
    EXPECT_LT(got[4].param("rate")->values[0], 0.0);
    EXPECT_EQ(got[6].hands, Hands::kLeft);
    EXPECT_EQ(got[7].hands, Hands::kBoth);
    for (const auto& g : got) {
        EXPECT_LT(g.start_ns, g.end_ns);
        EXPECT_LE(g.end_ns, g.decided_ns);
    }
}

TEST(Spotter, AMinuteOfRandomHandMotionGivesAtMostOneFalseGesture)
{
    const UserProfile u = UserProfile::random("fidget", 1234);
    const SimulatedSentence s = simulate_garbage(u, Side::kRight, 60, 99);
    auto spotter = HandSpotter::create(models(), Side::kRight);
    ASSERT_TRUE(spotter.ok());
    std::vector<std::string> spotted;
    for (size_t k = 0; k < s.readings.size(); ++k) {
        HandSample x;
        x.stamp_ns = static_cast<std::int64_t>(k) * 16'666'667;
        x.angles = s.readings[k].angles;
        x.wrist = s.readings[k].wrist;
        for (auto& g : (*spotter)->push(x)) spotted.push_back(g.symbol);
    }
    for (auto& g : (*spotter)->finish()) spotted.push_back(g.symbol);
    EXPECT_LE(spotted.size(), 1u) << ::testing::PrintToString(spotted);
}

SpottedGesture pointing(Hands h, std::int64_t start, std::int64_t end, double x)
{
    SpottedGesture g;
    g.symbol = "PTI";
    g.cls = GestureClass::kPoint;
    g.hands = h;
    g.start_ns = start;
    g.end_ns = end;
    g.params.push_back(Param{"target", Param::Kind::kPoint, {}, {Eigen::Vector3d(x, 0, 0)}, ""});
    return g;
}

TEST(Spotter, TwoOverlappingPointingsAreOneArea)
{
    auto both = pair_hands(pointing(Hands::kLeft, 0, 10, 1.0), pointing(Hands::kRight, 5, 20, 2.0));
    ASSERT_TRUE(both);
    EXPECT_EQ(both->symbol, "PT2");
    EXPECT_EQ(both->start_ns, 0);
    EXPECT_EQ(both->end_ns, 20);
    const Param* c = both->param("corners");
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->points[0].x(), 1.0);
    EXPECT_EQ(c->points[1].x(), 2.0);
    EXPECT_FALSE(pair_hands(pointing(Hands::kLeft, 0, 10, 1.0), pointing(Hands::kRight, 11, 20, 2.0)));
    SpottedGesture grasp = pointing(Hands::kRight, 0, 10, 0);
    grasp.symbol = "GPW";
    grasp.cls = GestureClass::kGrasp;
    EXPECT_FALSE(pair_hands(pointing(Hands::kLeft, 0, 10, 1.0), grasp));
}

TEST(Spotter, ModelsOfTheWrongShapeAreRefused)
{
    hmm::ModelSet small = make_models(ModelShape{.dim = 10});
    EXPECT_EQ(HandSpotter::create(small, Side::kLeft).error().message(),
              "gesture models have 10 dimensions, the features 44: train them on pbi-gesture's features");
}

}  // namespace
}  // namespace pbi::gesture
