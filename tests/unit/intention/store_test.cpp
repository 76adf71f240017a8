// Model files: a round trip keeps every statistic and so every score; bad files are
// refused with their reason; a failed save leaves the old file.
#include "intention/store.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <fstream>

#include <unistd.h>

#include <pbi_idl/parameters.hpp>

#include "intention/monitor.hpp"
#include "intention/network.hpp"
#include "intention/simulate.hpp"

namespace pbi::intention {
namespace {

namespace fs = std::filesystem;

ProgramModel sample_model(const std::string& name, double dx, const ModelOptions& options = {})
{
    Execution e;
    for (int t = 0; t <= 20; ++t) {
        e.poses.push_back({0.2 * t, dx + 0.1 * t, 0.05 * t * t / 20, 0.1 * t});
    }
    e.actions = {{0.2, 2.0}, {2.2, 3.8}};
    std::vector<msg::PrimitiveCall> calls = {goto_call(dx + 2, 0.2),
                                             msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")})};
    return *ProgramModel::build(name, calls, {e, e}, options);
}

class IntentionStoreTest : public ::testing::Test {
protected:
    fs::path dir = fs::temp_directory_path() / ("pbi-intention-store-" + std::to_string(::getpid()));
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }
};

TEST_F(IntentionStoreTest, RoundTripKeepsEveryScore)
{
    const ProgramModel a = sample_model("a", 0), b = sample_model("b", 5);
    const std::string path = (dir / "models.pb").string();
    auto w = save_models(path, {&a, &b});
    ASSERT_TRUE(w) << w.error().message();
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temporary left
    auto loaded = load_models(path);
    ASSERT_TRUE(loaded) << loaded.error().message();
    ASSERT_EQ(loaded->size(), 2u);
    const ProgramModel& a2 = (*loaded)[0];
    EXPECT_EQ(a2.name(), "a");
    EXPECT_EQ(a2.primitives(), a.primitives());
    EXPECT_EQ(a2.executions(), 2u);
    Network n1({&a, &b}), n2({&(*loaded)[0], &(*loaded)[1]});
    for (int t = 0; t < 30; ++t) {
        const Observation o{0, 0.15 * t, 0.01 * t, 0.1 * t};
        n1.step(o);
        n2.step(o);
        for (std::size_t i = 0; i < n1.state_count(); ++i) {
            EXPECT_EQ(n1.tokens()[i], n2.tokens()[i]);
        }
    }
}

TEST_F(IntentionStoreTest, RoundTripKeepsAGotosConeAndItsOptions)
{
    ModelOptions cones;
    cones.goal_arcs = true;
    cones.start_offset = 0.3;
    cones.goal_radius = 0.4;
    cones.turn_limit = 0.5;
    cones.max_cone_spread = 0.3;
    const ProgramModel a = sample_model("a", 0, cones);
    ASSERT_TRUE(a.self_arc(1).cone);
    ASSERT_GT(a.stats(1).goal.direction.n, 0);
    const std::string path = (dir / "models.pb").string();
    ASSERT_TRUE(save_models(path, {&a}));
    auto loaded = load_models(path);
    ASSERT_TRUE(loaded) << loaded.error().message();
    const ProgramModel& a2 = (*loaded)[0];
    EXPECT_TRUE(a2.options().goal_arcs);
    EXPECT_EQ(a2.options().start_offset, 0.3);
    EXPECT_EQ(a2.options().goal_radius, 0.4);
    EXPECT_EQ(a2.options().turn_limit, 0.5);
    EXPECT_EQ(a2.options().max_cone_spread, 0.3);
    const GoalStats &g = a.stats(1).goal, &g2 = a2.stats(1).goal;
    EXPECT_EQ(g2.direction.n, g.direction.n);
    EXPECT_EQ(g2.direction.mean_sin, g.direction.mean_sin);
    EXPECT_EQ(g2.drive.mean_cos, g.drive.mean_cos);
    EXPECT_EQ(g2.turning, g.turning);
    for (int t = 0; t < 30; ++t) {
        const double x = 0.1 * t, y = 0.01 * t, theta = 0.1 * t;
        EXPECT_EQ(a2.self_arc(1).log_density(x, y, theta), a.self_arc(1).log_density(x, y, theta));
    }
}

TEST_F(IntentionStoreTest, AnswersAreKeptWithTheModelsAndAFileWithoutThemHasNone)
{
    const ProgramModel a = sample_model("a", 0);
    const std::string path = (dir / "models.pb").string();
    ASSERT_TRUE(save_models(path, {&a}));  // as every file written before answers were kept
    auto none = load_answers(path);
    ASSERT_TRUE(none) << none.error().message();
    EXPECT_TRUE(none->empty());
    ASSERT_TRUE(save_models(path, {&a}, {{"a", Answers{3, 1, -1.4}}, {"gone", Answers{0, 2, 1.4}}}));
    auto back = load_answers(path);
    ASSERT_TRUE(back) << back.error().message();
    ASSERT_EQ(back->size(), 2u);
    EXPECT_EQ(back->at("a").accepts, 3u);
    EXPECT_EQ(back->at("a").declines, 1u);
    EXPECT_EQ(back->at("a").offset, -1.4);
    EXPECT_EQ(back->at("gone").declines, 2u);
    EXPECT_EQ(load_models(path)->size(), 1u);
    ASSERT_TRUE(save_models(path, {&a}, {{"a", Answers{0, 0, NAN}}}));
    auto bad = load_answers(path);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().message(), path + ": answers of program 'a': offset nan is not a finite number");
}

TEST_F(IntentionStoreTest, BadFilesAreRefusedWithTheirReason)
{
    const std::string missing = (dir / "none.pb").string();
    auto r = load_models(missing);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), missing + ": cannot open: No such file or directory");
    const std::string junk = (dir / "junk.pb").string();
    std::ofstream(junk) << "this is not protobuf \xff\xff\xff";
    r = load_models(junk);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), junk + ": not a program model file (protobuf parse failed)");
    const std::string empty = (dir / "empty.pb").string();
    std::ofstream(empty).close();
    r = load_models(empty);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), empty + ": version 0 (this build reads 1..1)");
}

TEST_F(IntentionStoreTest, FailedSaveLeavesTheOldFile)
{
    const ProgramModel a = sample_model("a", 0);
    const std::string path = (dir / "models.pb").string();
    ASSERT_TRUE(save_models(path, {&a}));
    const auto size = fs::file_size(path);
    // The temporary file cannot be made: a directory is in its place.
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    fs::create_directories(tmp);
    auto w = save_models(path, {&a, &a});
    ASSERT_FALSE(w);
    EXPECT_EQ(w.error().message().rfind(tmp + ": cannot create: ", 0), 0u) << w.error().message();
    EXPECT_EQ(fs::file_size(path), size);
    EXPECT_TRUE(load_models(path));
}

// The disk failing at each step of a save (base::FaultyFileSystem): the error names the
// file and the reason, and the models on disk stay the ones saved before.
TEST_F(IntentionStoreTest, ADiskThatFailsAtAnyStepOfASaveKeepsTheOldModels)
{
    using Fault = base::FaultyFileSystem::Fault;
    const ProgramModel a = sample_model("a", 0), b = sample_model("b", 5);
    const std::string path = (dir / "models.pb").string();
    base::FaultyFileSystem disk;
    ASSERT_TRUE(save_models(path, {&a}, disk));
    for (const auto& [fault, reason] : {std::pair{Fault::kShortWrite, ": write failed: No space left on device"},
                                        std::pair{Fault::kFailedSync, ": fsync failed: Input/output error"},
                                        std::pair{Fault::kFailedRename, ": rename failed: Invalid cross-device link"}}) {
        disk.arm(fault);
        auto w = save_models(path, {&a, &b}, disk);
        ASSERT_FALSE(w);
        EXPECT_NE(w.error().message().find(path), std::string::npos) << w.error().message();
        EXPECT_NE(w.error().message().find(reason), std::string::npos) << w.error().message();
        auto loaded = load_models(path);
        ASSERT_TRUE(loaded) << loaded.error().message();
        EXPECT_EQ(loaded->size(), 1u);
    }
    disk.arm(Fault::kCrashBeforeRename);
    EXPECT_THROW((void)save_models(path, {&a, &b}, disk), base::FaultyFileSystem::SimulatedCrash);
    auto loaded = load_models(path);
    ASSERT_TRUE(loaded) << loaded.error().message();
    EXPECT_EQ(loaded->size(), 1u);
    EXPECT_EQ(disk.fired(), 4u);
}

TEST_F(IntentionStoreTest, MonitorRestoresModelsOfUnchangedPrograms)
{
    const ProgramModel a = sample_model("a", 0);
    Monitor m;
    m.set_program("a", a.primitives());
    m.set_program("c", {goto_call(1, 1)});
    ASSERT_TRUE(m.restore_model(a));
    EXPECT_EQ(m.models().size(), 1u);
    EXPECT_EQ(m.network().state_count(), 1u + 4);
    auto r = m.restore_model(sample_model("b", 0));
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "model of program 'b': the program is not in the library");
    ProgramModel changed = sample_model("c", 0);
    r = m.restore_model(changed);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "model of program 'c': the program's primitives have changed since (2 modelled, 1 now)");
    // A Monitor with goal cones makes them for a model stored without, from its statistics.
    MonitorConfig cones;
    cones.model.goal_arcs = true;
    Monitor with(cones);
    with.set_program("a", a.primitives());
    ASSERT_FALSE(a.self_arc(1).cone);
    ASSERT_TRUE(with.restore_model(a));
    ASSERT_TRUE(with.model("a")->self_arc(1).cone);
    EXPECT_EQ(with.model("a")->stats(1).goal.direction.n, a.stats(1).goal.direction.n);
}

TEST(IntentionProgramModelFromStats, RefusesInconsistentStatistics)
{
    const ProgramModel a = sample_model("a", 0);
    std::vector<StateStats> st;
    for (std::size_t k = 0; k < a.state_count(); ++k) {
        st.push_back(a.stats(k));
    }
    auto short_list = st;
    short_list.pop_back();
    auto r = ProgramModel::from_stats("a", a.primitives(), short_list, 1, {});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "program 'a': 3 states for 2 primitives (expected 4)");
    auto nan = st;
    nan[1].self.position.mean.x() = std::nan("");
    r = ProgramModel::from_stats("a", a.primitives(), nan, 1, {});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "program 'a' state 1: statistics are not finite or out of range");
    auto neg = st;
    neg[2].on = -1;
    r = ProgramModel::from_stats("a", a.primitives(), neg, 1, {});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "program 'a' state 2: counts on -1, off 6 are not usable");
    auto goal = st;
    goal[1].goal.direction = {2, 0.9, 0.9};  // a resultant longer than 1
    r = ProgramModel::from_stats("a", a.primitives(), goal, 1, {});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "program 'a' state 1: goal statistics are not finite or out of range");
    goal[1].goal = {};
    goal[1].goal.turning = -1;
    r = ProgramModel::from_stats("a", a.primitives(), goal, 1, {});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().message(), "program 'a' state 1: goal statistics are not finite or out of range");
}

}  // namespace
}  // namespace pbi::intention
