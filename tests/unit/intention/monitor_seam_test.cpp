// intention::MonitorSeam, with no bus: the arbiter's statuses, the robot's primitive
// statuses and poses as pbi-interpret hands them over. What it feeds the Monitor is
// checked against a reference Monitor given the calls by hand (the same models, ticks and
// suggestions, bit for bit); when it holds a suggestion, what it publishes and the ids,
// lines and requests, the clock rules and the models file against hand-worked cases.
#include "intention/monitor_seam.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "intention/store.hpp"
#include "seam_feed.hpp"
#include "temp_dir.hpp"

namespace pbi::intention {
namespace {

namespace fs = std::filesystem;
using namespace seam_feed;

constexpr int64_t kSecond = 1'000'000'000;

std::string fixed2(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

msg::SuggestionResponse answer(const std::string& robot, const std::string& id, msg::SuggestionAnswer a,
                               const std::string& by)
{
    msg::SuggestionResponse r;
    r.robot_id(robot);
    r.suggestion_id(id);
    r.answer(a);
    r.responder(by);
    return r;
}

class MonitorSeamTest : public ::testing::Test {
protected:
    // tour twice and corner twice run as programs through a seam: its models file.
    static void SetUpTestSuite()
    {
        trained_ = std::make_unique<pbi::testing::TempDir>("seam-trained");
        MonitorSeamConfig c;
        c.robots = {"cye"};
        c.models_file = trained_->file("trained.models.pb");
        Recorder out;
        MonitorSeam seam(c, out);
        seam.on_library(library({{"tour", tour()}, {"corner", corner()}}));
        RobotFeed f;
        auto send = [&seam](const auto& m) { deliver(seam, m); };
        double clock = 0;
        int run = 0;
        for (uint64_t s = 1; s <= 2; ++s) {
            for (const auto& [name, calls, seed] : {std::tuple{"tour", tour(), s}, std::tuple{"corner", corner(), 10 + s}}) {
                const Execution e = run50(calls, seed, clock);
                f.run(send, "train-" + std::to_string(++run), name, e);
                clock = e.poses.back().t + 1;
            }
        }
        ASSERT_TRUE(fs::exists(c.models_file));
    }
    static void TearDownTestSuite() { trained_.reset(); }

    void SetUp() override
    {
        config_.robots = {"cye", "pal"};
        config_.id_prefix = "p-";
        config_.priority = 4;
        config_.models_file = dir_.file("programs.models.pb");
        feed_.ref = &ref_;
    }

    MonitorSeam& make(const std::map<std::string, std::vector<msg::PrimitiveCall>>& programs)
    {
        seam_ = std::make_unique<MonitorSeam>(config_, out_, [this] { return wall_; });
        seam_->on_library(library(programs));
        ref_.set_library(programs);
        return *seam_;
    }
    // The trained models restored, into the seam and the reference alike.
    MonitorSeam& trained()
    {
        fs::copy_file(trained_->file("trained.models.pb"), config_.models_file);
        MonitorSeam& seam = make({{"tour", tour()}, {"corner", corner()}});
        EXPECT_EQ(seam.restore(), 2u);
        auto models = load_models(config_.models_file);
        EXPECT_TRUE(models);
        for (auto& m : *models) {
            EXPECT_TRUE(ref_.restore_model(m));
        }
        return seam;
    }
    auto to_seam()
    {
        return [this](const auto& m) { deliver(*seam_, m); };
    }
    // Drives by hand along the start of tour until the seam publishes a suggestion; the
    // poses left.
    std::vector<Observation> drive_until_suggested(uint64_t seed)
    {
        auto rest = feed_.drive_until(to_seam(), run50(tour_start(), seed, 10000).poses,
                                      [this] { return !out_.suggestions.empty(); });
        EXPECT_FALSE(out_.suggestions.empty()) << "driving the start of tour was not suggested";
        return rest;
    }

    static std::unique_ptr<pbi::testing::TempDir> trained_;
    pbi::testing::TempDir dir_{"seam"};
    MonitorSeamConfig config_;
    Recorder out_;
    int64_t wall_ = 1'700'000'000 * kSecond;
    std::unique_ptr<MonitorSeam> seam_;
    Monitor ref_{config_.monitor};
    RobotFeed feed_;  // of cye, its reference ref_ (SetUp)
};

std::unique_ptr<pbi::testing::TempDir> MonitorSeamTest::trained_;

TEST(PrimitiveIndex, ReadsTheIndexOfItsOwnRequestOnly)
{
    EXPECT_EQ(primitive_index("run-1/2.7", "run-1"), std::optional<std::size_t>(2));
    EXPECT_EQ(primitive_index("run-1/12.0", "run-1"), std::optional<std::size_t>(12));
    EXPECT_EQ(primitive_index("run-1/0.", "run-1"), std::optional<std::size_t>(0));
    EXPECT_EQ(primitive_index("run-12/0.1", "run-1"), std::nullopt);  // another request
    EXPECT_EQ(primitive_index("run-1/0.1", "run-12"), std::nullopt);
    EXPECT_EQ(primitive_index("run-1x0.1", "run-1"), std::nullopt);
    EXPECT_EQ(primitive_index("run-1/.3", "run-1"), std::nullopt);    // no index
    EXPECT_EQ(primitive_index("run-1/3", "run-1"), std::nullopt);     // no sequence
    EXPECT_EQ(primitive_index("run-1/3-4", "run-1"), std::nullopt);
    EXPECT_EQ(primitive_index("run-1/", "run-1"), std::nullopt);
    EXPECT_EQ(primitive_index("run-1", "run-1"), std::nullopt);
}

TEST_F(MonitorSeamTest, AProgramRunGivesTheMonitorItsSpansAndPosesAndTheModelGoesToEveryRobotAndTheFile)
{
    MonitorSeam& seam = make({{"tour", tour()}});
    const Execution e = run50(tour(), 1, 100);
    std::size_t while_running = 0;
    feed_.run(
        [&](const auto& m) {
            deliver(seam, m);
            while_running += seam.busy("cye");
        },
        "r1", "tour", e);
    EXPECT_GT(while_running, e.poses.size());  // busy from the first status to the last
    EXPECT_FALSE(seam.busy("cye"));
    EXPECT_FALSE(seam.monitor("cye")->running("tour"));

    const ProgramModel* m = seam.monitor("cye")->model("tour");
    const ProgramModel* want = ref_.model("tour");
    ASSERT_NE(m, nullptr);
    ASSERT_NE(want, nullptr);
    EXPECT_EQ(m->executions(), 1u);
    ASSERT_EQ(m->state_count(), 5u);
    for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_EQ(m->stats(k).on, want->stats(k).on) << k;
        EXPECT_EQ(m->stats(k).off, want->stats(k).off) << k;
        EXPECT_EQ(m->self_arc(k).position.mean(), want->self_arc(k).position.mean()) << k;
    }
    // The other robot's Monitor has it too.
    ASSERT_NE(seam.monitor("pal")->model("tour"), nullptr);
    EXPECT_EQ(seam.monitor("pal")->model("tour")->stats(1).on, want->stats(1).on);
    // A trellis per 5 Hz tick, no suggestion of the program that runs.
    EXPECT_EQ(out_.trellises.size(), feed_.ticks);
    EXPECT_GT(feed_.ticks, 10u);
    EXPECT_TRUE(out_.suggestions.empty());
    EXPECT_TRUE(out_.requests.empty());
    EXPECT_TRUE(out_.lines.empty());
    for (const auto& t : out_.trellises) {
        EXPECT_EQ(t.robot_id(), "cye");
        EXPECT_EQ(t.scores().size(), 1u);  // s00 only: no model until the run ended
    }
    // Saved.
    auto saved = load_models(config_.models_file);
    ASSERT_TRUE(saved);
    ASSERT_EQ(saved->size(), 1u);
    EXPECT_EQ((*saved)[0].name(), "tour");
    EXPECT_EQ((*saved)[0].stats(2).on, want->stats(2).on);

    // A robot the config does not name changes nothing.
    seam.on_task_status(status("ghost", {task("g", "tour", 3)}));
    seam.on_robot_state(state("ghost", 500, 1, 1));
    EXPECT_EQ(seam.monitor("ghost"), nullptr);
    EXPECT_FALSE(seam.busy("ghost"));
    EXPECT_EQ(out_.trellises.size(), feed_.ticks);
}

TEST_F(MonitorSeamTest, TheLastSuccessMayComeAfterTheEndOfTheRun)
{
    MonitorSeam& seam = make({{"tour", tour()}});
    const Execution e = run50(tour(), 2, 100);
    feed_.run(to_seam(), "r1", "tour", e, /*last_success=*/false);
    // Ended by the arbiter, its last primitive's SUCCEEDED still on its way.
    EXPECT_TRUE(seam.monitor("cye")->running("tour"));
    EXPECT_EQ(seam.monitor("cye")->model("tour"), nullptr);
    seam.on_primitive_status(primitive("cye", "r1", 2, msg::PRIMITIVE_SUCCEEDED, *feed_.last));
    (void)ref_.primitive_ended("tour", 2, seconds(ns(*feed_.last)));
    (void)ref_.program_ended("tour", {});
    const ProgramModel* m = seam.monitor("cye")->model("tour");
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->stats(3).on, ref_.model("tour")->stats(3).on);
    EXPECT_TRUE(fs::exists(config_.models_file));
}

TEST_F(MonitorSeamTest, ARunWhoseLastSuccessNeverComesIsAbortedAfterASecond)
{
    MonitorSeam& seam = make({{"tour", tour()}});
    feed_.run(to_seam(), "r1", "tour", run50(tour(), 2, 100), /*last_success=*/false);
    seam.tick(wall_ + kSecond);  // not more than a second yet
    EXPECT_TRUE(seam.monitor("cye")->running("tour"));
    seam.tick(wall_ + kSecond + 1);
    EXPECT_FALSE(seam.monitor("cye")->running("tour"));
    EXPECT_EQ(seam.monitor("cye")->model("tour"), nullptr);
    EXPECT_FALSE(fs::exists(config_.models_file));
    // Late statuses of that run change nothing: it is not followed again.
    seam.on_primitive_status(primitive("cye", "r1", 2, msg::PRIMITIVE_SUCCEEDED, *feed_.last));
    seam.on_task_status(status("cye", {task("r1", "tour", 3)}));
    EXPECT_FALSE(seam.monitor("cye")->running("tour"));
    EXPECT_EQ(seam.monitor("cye")->model("tour"), nullptr);
}

TEST_F(MonitorSeamTest, ARunTheArbiterDropsHalfWayTeachesNothing)
{
    MonitorSeam& seam = make({{"tour", tour()}});
    seam.on_task_status(status("cye", {task("r1", "tour", 3)}));
    seam.on_primitive_status(primitive("cye", "r1", 0, msg::PRIMITIVE_RUNNING, 100));
    seam.on_robot_state(state("cye", 100.1, 0, 0));
    seam.on_primitive_status(primitive("cye", "r1", 0, msg::PRIMITIVE_SUCCEEDED, 101));
    // A command of another request: not one of its spans.
    seam.on_primitive_status(primitive("cye", "r2", 1, msg::PRIMITIVE_SUCCEEDED, 101));
    EXPECT_TRUE(seam.monitor("cye")->running("tour"));
    // A Stop overrides it: it is in no list any more.
    seam.on_task_status(status("cye", {task("stop")}, {}, {}, "stop", msg::ARBITRATION_OVERRIDE));
    EXPECT_FALSE(seam.busy("cye"));
    seam.tick(wall_ + 2 * kSecond);
    EXPECT_FALSE(seam.monitor("cye")->running("tour"));
    EXPECT_EQ(seam.monitor("cye")->model("tour"), nullptr);
    EXPECT_FALSE(fs::exists(config_.models_file));
}

TEST_F(MonitorSeamTest, BusyIsAProgramRunningOrSuspended)
{
    MonitorSeam& seam = make({{"tour", tour()}});
    seam.on_task_status(status("cye", {task("g1")}));
    EXPECT_FALSE(seam.busy("cye"));  // a plain command
    seam.on_task_status(status("cye", {task("g1")}, {}, {task("r1", "tour", 3)}));
    EXPECT_FALSE(seam.busy("cye"));  // a program that only waits
    EXPECT_FALSE(seam.monitor("cye")->running("tour"));
    seam.on_task_status(status("cye", {task("g1")}, {task("r1", "tour", 3)}));
    EXPECT_TRUE(seam.busy("cye"));   // suspended: still its execution
    EXPECT_FALSE(seam.monitor("cye")->running("tour"));  // followed only once it runs
    seam.on_task_status(status("cye", {task("r1", "tour", 3)}));
    EXPECT_TRUE(seam.busy("cye"));
    EXPECT_TRUE(seam.monitor("cye")->running("tour"));
    EXPECT_FALSE(seam.busy("pal"));
    // A program the library lacks is not followed (logged), though the robot is busy with it.
    seam.on_task_status(status("pal", {task("x", "nope", 2)}));
    EXPECT_TRUE(seam.busy("pal"));
    EXPECT_FALSE(seam.monitor("pal")->running("nope"));
}

TEST_F(MonitorSeamTest, SuggestsWhatTheMonitorSuggestsUnderItsPrefixWithOneLinePerSuggestion)
{
    trained();
    feed_.drive(to_seam(), run50(tour_start(), 77, 10000).poses);
    ASSERT_FALSE(feed_.suggested.empty());
    ASSERT_EQ(out_.suggestions.size(), feed_.suggested.size());
    std::set<std::string> ids;
    for (std::size_t i = 0; i < feed_.suggested.size(); ++i) {
        const Suggestion& want = feed_.suggested[i];
        const msg::Suggestion& got = out_.suggestions[i];
        EXPECT_EQ(got.robot_id(), "cye");
        EXPECT_EQ(got.suggestion_id(), "p-" + want.id);
        EXPECT_EQ(got.stamp(), wall_);
        EXPECT_EQ(got.program_name(), want.program);
        EXPECT_EQ(got.state(), want.state);
        EXPECT_EQ(got.confidence(), want.confidence);
        EXPECT_EQ(got.remaining(), want.remaining);
        ids.insert(got.suggestion_id());
    }
    EXPECT_EQ(out_.suggestions[0].program_name(), "tour");
    // One line for each id, at its first issue, numbered from 1.
    ASSERT_EQ(out_.lines.size(), ids.size());
    std::set<std::string> said;
    std::size_t n = 0;
    for (const auto& s : out_.suggestions) {
        if (!said.insert(s.suggestion_id()).second) {
            continue;
        }
        const msg::Interpretation& line = out_.lines[n++];
        EXPECT_EQ(line.interpretation_id(), "p-i" + std::to_string(n));
        EXPECT_EQ(line.robot_id(), "cye");
        EXPECT_EQ(line.rule(), "suggestion");
        EXPECT_TRUE(line.understood());
        EXPECT_EQ(line.stamp(), wall_);
        EXPECT_EQ(line.summary(), "suggesting the rest of program tour: " + std::to_string(s.remaining().size()) +
                                      " primitives from step " + std::to_string(s.state() + 1) + " (confidence " +
                                      fixed2(s.confidence()) + "; say yes or no)");
    }
    // A trellis per tick: every state of the network, frames in order.
    ASSERT_EQ(out_.trellises.size(), feed_.ticks);
    for (std::size_t i = 0; i < out_.trellises.size(); ++i) {
        EXPECT_EQ(out_.trellises[i].frame(), i);
        EXPECT_EQ(out_.trellises[i].scores().size(), 10u);  // s00, tour/0..4, corner/0..3
    }
    EXPECT_EQ(out_.trellises[0].state_labels()[0], "s00");
    EXPECT_TRUE(out_.requests.empty());
}

TEST_F(MonitorSeamTest, NoSuggestionIsPublishedWhileTheRobotRunsAProgram)
{
    MonitorSeam& seam = trained();
    seam.on_task_status(status("cye", {task("x", "corner", 2)}, {}, {}, "x", msg::ARBITRATION_START, ns(9999)));
    (void)ref_.program_started("corner", 9999);
    feed_.drive(to_seam(), run50(tour_start(), 77, 10000).poses);
    EXPECT_FALSE(feed_.suggested.empty()) << "the Monitor would suggest tour";
    EXPECT_TRUE(out_.suggestions.empty());
    EXPECT_TRUE(out_.lines.empty());
    EXPECT_EQ(out_.trellises.size(), feed_.ticks);
}

TEST_F(MonitorSeamTest, NothingIsSuggestedWhileTheArbiterRecordsAProgram)
{
    MonitorSeam& seam = trained();
    msg::ArbitrationStatus learning = status("cye", {}, {}, {}, "p", msg::ARBITRATION_START, ns(9999));
    learning.learning(true);
    learning.learning_program("three");
    seam.on_task_status(learning);
    ref_.set_teaching(true);
    feed_.drive(to_seam(), run50(tour_start(), 77, 10000).poses);
    EXPECT_TRUE(out_.suggestions.empty());
    EXPECT_TRUE(out_.lines.empty());
    // Recording over: the same drive is suggested again.
    learning.learning(false);
    seam.on_task_status(learning);
    ref_.set_teaching(false);
    feed_.drive(to_seam(), run50(tour_start(), 77, 20000).poses);
    EXPECT_FALSE(out_.suggestions.empty());
}

TEST_F(MonitorSeamTest, TwoProgramsOnOnePathAreCandidatesAndTheAnswerPicksOne)
{
    // "again" is tour under another name, with tour's very model: nothing tells them apart.
    auto models = load_models(trained_->file("trained.models.pb"));
    ASSERT_TRUE(models);
    for (const auto& m : std::vector<ProgramModel>(*models)) {
        if (m.name() == "tour") {
            std::vector<StateStats> stats;
            for (std::size_t k = 0; k < m.state_count(); ++k) {
                stats.push_back(m.stats(k));
            }
            models->push_back(*ProgramModel::from_stats("again", m.primitives(), stats, m.executions(), m.options()));
        }
    }
    std::vector<const ProgramModel*> all;
    for (const auto& m : *models) {
        all.push_back(&m);
    }
    ASSERT_TRUE(save_models(config_.models_file, all));
    MonitorSeam& seam = make({{"tour", tour()}, {"again", tour()}, {"corner", corner()}});
    ASSERT_EQ(seam.restore(), 3u);
    for (auto& m : *models) {
        ASSERT_TRUE(ref_.restore_model(m));
    }
    drive_until_suggested(77);
    const msg::Suggestion s = out_.suggestions.back();
    ASSERT_EQ(s.candidates().size(), 2u);
    EXPECT_EQ(s.program_name(), s.candidates()[0].program_name());
    const std::set<std::string> names{s.candidates()[0].program_name(), s.candidates()[1].program_name()};
    EXPECT_EQ(names, (std::set<std::string>{"tour", "again"}));
    EXPECT_NEAR(s.candidates()[0].confidence(), s.candidates()[1].confidence(), 1e-12);
    EXPECT_NE(out_.lines.back().summary().find("; or is it " + s.candidates()[1].program_name() + " ("), std::string::npos)
        << out_.lines.back().summary();
    // The GUI's "one or three?": the second candidate picked.
    msg::SuggestionResponse yes = answer("cye", s.suggestion_id(), msg::SUGGESTION_ACCEPT, "gui");
    yes.program_name(s.candidates()[1].program_name());
    seam.on_response(yes);
    ASSERT_EQ(out_.requests.size(), 1u);
    EXPECT_EQ(out_.requests[0].primitives(), s.candidates()[1].remaining());
    EXPECT_EQ(out_.lines.back().summary().rfind("running the rest of program " + s.candidates()[1].program_name() + " (", 0), 0u);
    EXPECT_EQ(seam.monitor("cye")->answers().at(s.candidates()[1].program_name()).accepts, 1u);
}

TEST_F(MonitorSeamTest, AcceptRunsTheRestOnceAndHoldsSuggestionsUntilItEnds)
{
    MonitorSeam& seam = trained();
    const std::vector<Observation> rest = drive_until_suggested(77);
    ASSERT_FALSE(out_.suggestions.empty());
    const msg::Suggestion s = out_.suggestions.back();
    ASSERT_EQ(out_.lines.size(), 1u);
    // Another robot's answer, or an id never issued: nothing.
    seam.on_response(answer("pal", s.suggestion_id(), msg::SUGGESTION_ACCEPT, "gui"));
    seam.on_response(answer("cye", "p-nope#1", msg::SUGGESTION_ACCEPT, "gui"));
    seam.on_response(answer("ghost", s.suggestion_id(), msg::SUGGESTION_ACCEPT, "gui"));
    EXPECT_TRUE(out_.requests.empty());
    EXPECT_EQ(out_.lines.size(), 1u);

    wall_ += 5 * kSecond;
    seam.on_response(answer("cye", s.suggestion_id(), msg::SUGGESTION_ACCEPT, "gui"));
    ASSERT_EQ(out_.requests.size(), 1u);
    const msg::TaskRequest& q = out_.requests[0];
    EXPECT_EQ(q.robot_id(), "cye");
    EXPECT_EQ(q.request_id(), "p-s2");  // the line of the suggestion was 1
    EXPECT_EQ(q.stamp(), wall_);
    EXPECT_EQ(q.action(), msg::TASK_EXECUTE);
    EXPECT_EQ(q.task(), "Suggestion");
    EXPECT_EQ(q.priority(), 4);
    EXPECT_EQ(q.source(), "suggestion");
    EXPECT_EQ(q.primitives(), s.remaining());
    EXPECT_TRUE(q.program_name().empty());
    ASSERT_EQ(out_.lines.size(), 2u);
    EXPECT_EQ(out_.lines[1].interpretation_id(), "p-i2");
    EXPECT_EQ(out_.lines[1].request_id(), "p-s2");
    EXPECT_EQ(out_.lines[1].summary(), "running the rest of program tour (suggestion " + s.suggestion_id() +
                                           ", accepted by gui): " + std::to_string(s.remaining().size()) +
                                           " primitives from step " + std::to_string(s.state() + 1));
    EXPECT_TRUE(seam.busy("cye"));
    // Answered once: the voice's answer to it changes nothing.
    seam.on_response(answer("cye", s.suggestion_id(), msg::SUGGESTION_ACCEPT, "voice"));
    seam.on_response(answer("cye", s.suggestion_id(), msg::SUGGESTION_DECLINE, "voice"));
    EXPECT_EQ(out_.requests.size(), 1u);
    EXPECT_EQ(out_.lines.size(), 2u);
    // The rest of the drive: not suggested again (accepted, and the robot busy with it).
    const std::size_t before = out_.suggestions.size();
    feed_.drive(to_seam(), rest);
    EXPECT_EQ(out_.suggestions.size(), before);
    // Busy while a status lists the request; followed until the arbiter's outcome for it
    // is final (COMPLETE, REJECT, OVERRIDE), so a later status that lists it again counts.
    seam.on_task_status(status("cye", {task("g1")}, {}, {task("p-s2")}));
    EXPECT_TRUE(seam.busy("cye"));
    seam.on_task_status(status("cye", {}, {}, {}, "p-s2", msg::ARBITRATION_START));
    EXPECT_FALSE(seam.busy("cye"));
    seam.on_task_status(status("cye", {task("p-s2")}));
    EXPECT_TRUE(seam.busy("cye"));
    seam.on_task_status(status("cye", {}, {}, {}, "p-s2", msg::ARBITRATION_COMPLETE));
    EXPECT_FALSE(seam.busy("cye"));
    seam.on_task_status(status("cye", {}, {}, {task("p-s2")}));
    EXPECT_FALSE(seam.busy("cye"));
}

TEST_F(MonitorSeamTest, DeclineSuppressesTheProgramUntilTheUserDoesSomethingElse)
{
    MonitorSeam& seam = trained();
    const std::vector<Observation> rest = drive_until_suggested(78);
    ASSERT_FALSE(out_.suggestions.empty());
    const msg::Suggestion s = out_.suggestions.back();
    seam.on_response(answer("cye", s.suggestion_id(), msg::SUGGESTION_DECLINE, "gui"));
    ref_.decline(s.suggestion_id().substr(2));
    EXPECT_TRUE(out_.requests.empty());
    EXPECT_FALSE(seam.busy("cye"));
    ASSERT_EQ(out_.lines.size(), 2u);
    EXPECT_EQ(out_.lines[1].interpretation_id(), "p-i2");
    EXPECT_EQ(out_.lines[1].summary(), "declined suggestion " + s.suggestion_id() +
                                           " (program tour, by gui): not suggested again until something else is done");
    EXPECT_TRUE(out_.lines[1].request_id().empty());
    // The rest of the drive: suppressed, as in the Monitor.
    const std::size_t before = feed_.suggested.size();
    feed_.drive(to_seam(), rest);
    EXPECT_EQ(feed_.suggested.size(), before);
    EXPECT_EQ(out_.suggestions.size(), before);
    // A command the user gives is user activity: the next drive is suggested again.
    msg::TaskRequest q;
    q.robot_id("cye");
    seam.on_user_request(q);
    ref_.user_activity();
    feed_.drive(to_seam(), run50(tour_start(), 79, 20000).poses);
    ASSERT_GT(feed_.suggested.size(), before);
    ASSERT_EQ(out_.suggestions.size(), feed_.suggested.size());
    EXPECT_EQ(out_.suggestions.back().suggestion_id(), "p-" + feed_.suggested.back().id);
    EXPECT_NE(out_.suggestions.back().suggestion_id(), s.suggestion_id());
    // The decline moved tour's threshold for every robot, and a restarted seam keeps it.
    const double raised = seam.monitor("cye")->threshold("tour");
    EXPECT_GT(raised, 0.8);
    EXPECT_EQ(seam.monitor("pal")->threshold("tour"), raised);
    MonitorSeam again(config_, out_, [this] { return wall_; });
    again.on_library(library({{"tour", tour()}, {"corner", corner()}}));
    EXPECT_EQ(again.restore(), 2u);
    EXPECT_EQ(again.monitor("cye")->threshold("tour"), raised);
    EXPECT_EQ(again.monitor("cye")->answers().at("tour").declines, 1u);
}

TEST_F(MonitorSeamTest, RestoreTakesTheModelsOfUnchangedProgramsAndMovesADamagedFileAside)
{
    MonitorSeam& none = make({{"tour", tour()}});
    EXPECT_EQ(none.restore(), 0u);  // no file yet
    EXPECT_FALSE(fs::exists(config_.models_file));

    std::ofstream(config_.models_file) << "not a model file";
    EXPECT_EQ(none.restore(), 0u);
    EXPECT_FALSE(fs::exists(config_.models_file));
    ASSERT_TRUE(fs::exists(config_.models_file + ".damaged"));
    EXPECT_EQ(fs::file_size(config_.models_file + ".damaged"), 16u);
    fs::remove(config_.models_file + ".damaged");

    // corner is gone from the library, tour is unchanged: one model, for every robot.
    fs::copy_file(trained_->file("trained.models.pb"), config_.models_file);
    MonitorSeam& one = make({{"tour", tour()}});
    EXPECT_EQ(one.restore(), 1u);
    EXPECT_NE(one.monitor("cye")->model("tour"), nullptr);
    EXPECT_NE(one.monitor("pal")->model("tour"), nullptr);
    // tour changed: its model no longer fits.
    auto changed = tour();
    changed.pop_back();
    MonitorSeam& other = make({{"tour", changed}, {"corner", corner()}});
    EXPECT_EQ(other.restore(), 1u);
    EXPECT_EQ(other.monitor("cye")->model("tour"), nullptr);
    EXPECT_NE(other.monitor("cye")->model("corner"), nullptr);
}

TEST_F(MonitorSeamTest, ARobotClockThatGoesBackIsContinuedAndAJumpRestartsRecognition)
{
    MonitorSeam& seam = trained();
    auto steps = [&] { return seam.monitor("cye")->network().steps(); };
    // 5 Hz poses at home, each in the middle of its 0.2 s period: 11 ticks.
    for (int k = 0; k <= 10; ++k) {
        seam.on_robot_state(state("cye", 500.1 + 0.2 * k, 0, 0));
    }
    EXPECT_EQ(out_.trellises.size(), 11u);
    EXPECT_EQ(steps(), 11u);
    // pbi-robot restarted: its clock reads 10.1 after 502.1. The seam goes on from 502.1 +
    // 0.2 (one period) and restarts recognition: a tick, the first step of a fresh network.
    seam.on_robot_state(state("cye", 10.1, 0, 0));
    ASSERT_EQ(out_.trellises.size(), 12u);
    EXPECT_EQ(out_.trellises.back().stamp(), ns(10.1));  // the robot's own stamp
    EXPECT_EQ(steps(), 1u);
    seam.on_robot_state(state("cye", 10.3, 0, 0));
    seam.on_robot_state(state("cye", 10.5, 0, 0));
    EXPECT_EQ(out_.trellises.size(), 14u);
    EXPECT_EQ(steps(), 3u);
    // A clock that goes back by less than 0.5 s is the Monitor's: an older pose, ignored.
    seam.on_robot_state(state("cye", 10.1, 0, 0));
    EXPECT_EQ(out_.trellises.size(), 14u);
    // Jumps (reset_jump 1 m): 0.9 m in 0.2 s moves on; 1.1 m in 0.2 s restarts; 2 m in 0.6 s
    // moves on.
    seam.on_robot_state(state("cye", 10.7, 0.9, 0));
    EXPECT_EQ(steps(), 4u);
    seam.on_robot_state(state("cye", 10.9, 2.0, 0));
    EXPECT_EQ(steps(), 1u);
    seam.on_robot_state(state("cye", 11.5, 4.0, 0));
    EXPECT_EQ(steps(), 2u);
    // A pose with a NaN is passed over.
    seam.on_robot_state(state("cye", 11.7, std::nan(""), 0));
    EXPECT_EQ(steps(), 2u);
    EXPECT_EQ(out_.trellises.size(), 17u);
}

}  // namespace
}  // namespace pbi::intention
