// interpret_service::Core, with no bus: the shipped semantics database, a library file in a
// temporary folder, the intention seam trained through the Core itself. What goes where:
// the process's own suggestion reaches the interpreter once (its copy read back is passed
// over), "yes" reaches the seam after the interpreter's line, every TaskRequest goes
// through the one writer, a user's command is user activity, kept adjustments go to the
// keeper at once, program commands to the keeper and the seam.
#include "interpret_service/core.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <pbi_idl/parameters.hpp>

#include "messages.hpp"
#include "seam_feed.hpp"
#include "temp_dir.hpp"

namespace pbi::interpret_service {
namespace {

namespace fs = std::filesystem;
using namespace intention::seam_feed;
using intention::Execution;
using intention::Observation;

constexpr int64_t kSecond = 1'000'000'000;

// Everything written, and in which order ("request", "interpretation", "response",
// "suggestion", "program", "removed", "settle"; trellises are only counted).
struct Out : Core::Outputs {
    void request(const msg::TaskRequest& r) override { requests.push_back(r), log.push_back("request"); }
    void interpretation(const msg::Interpretation& i) override { lines.push_back(i), log.push_back("interpretation"); }
    void suggestion_response(const msg::SuggestionResponse& r) override { responses.push_back(r), log.push_back("response"); }
    void suggestion(const msg::Suggestion& s) override { suggestions.push_back(s), log.push_back("suggestion"); }
    void trellis(const msg::IntentionTrellis&) override { ++trellises; }
    void program(const msg::Program& p) override { programs.push_back(p), log.push_back("program"); }
    void program_removed(const std::string& name) override { removed.push_back(name), log.push_back("removed"); }
    void settle() override { log.push_back("settle"); }
    std::vector<msg::TaskRequest> requests;
    std::vector<msg::Interpretation> lines;
    std::vector<msg::SuggestionResponse> responses;
    std::vector<msg::Suggestion> suggestions;
    std::vector<msg::Program> programs;
    std::vector<std::string> removed, log;
    std::size_t trellises = 0;
};

class CoreTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        config_.interpreter.robots = {{"cye", {"cye"}}};
        config_.library = dir_.file("programs.pb");
        config_.seam.models_file = dir_.file("programs.models.pb");
    }
    Core& make()
    {
        library_ = std::make_unique<store::ProgramLibrary>(config_.library);
        core_ = std::make_unique<Core>(config_,
                                       interpretation::Semantics::load(std::string(PBI_SOURCE_DIR) + "/deploy/semantics.xml"),
                                       *library_, out_, "t-", [this] { return wall_; });
        core_->start();
        return *core_;
    }
    void handle(const Inbound& item) { core_->handle(item, wall_); }
    auto to_core()
    {
        return [this](const auto& m) { handle(Inbound(m)); };
    }

    // Words said just now, 0.3 s each.
    msg::SpeechEvent say(const std::string& parse, const std::string& words)
    {
        msg::SpeechEvent e = testing::speech_event(parse, words, wall_ - kSecond);
        e.event_id("speech-" + std::to_string(++said_));
        handle(e);
        return e;
    }
    // A Suggestion another process wrote.
    void suggested_elsewhere(const std::string& id)
    {
        msg::Suggestion s;
        s.robot_id("cye");
        s.suggestion_id(id);
        handle(s);
    }
    msg::ProgramCommand save(const std::string& name, std::vector<msg::PrimitiveCall> calls)
    {
        msg::ProgramCommand c;
        c.command_id("save-" + name);
        c.action(msg::PROGRAM_SAVE);
        c.source("test");
        msg::Program p;
        p.name(name);
        p.primitives(std::move(calls));
        c.target(p);
        handle(c);
        return c;
    }
    // tour and corner saved, each run twice as a program: their models.
    void teach()
    {
        save("tour", tour());
        save("corner", corner());
        double clock = 0;
        int run = 0;
        for (uint64_t s = 1; s <= 2; ++s) {
            for (const auto& [name, calls, seed] : {std::tuple{"tour", tour(), s}, std::tuple{"corner", corner(), 10 + s}}) {
                const Execution e = run50(calls, seed, clock);
                feed_.run(to_core(), "train-" + std::to_string(++run), name, e);
                clock = e.poses.back().t + 1;
            }
        }
        ASSERT_NE(core_->seam()->monitor("cye")->model("tour"), nullptr);
        ASSERT_NE(core_->seam()->monitor("cye")->model("corner"), nullptr);
    }
    // Drives the start of tour by hand until it is suggested; the poses left.
    std::vector<Observation> drive_until_suggested(uint64_t seed)
    {
        auto rest = feed_.drive_until(to_core(), run50(tour_start(), seed, 10000).poses,
                                      [this] { return !out_.suggestions.empty(); });
        EXPECT_FALSE(out_.suggestions.empty()) << "driving the start of tour was not suggested";
        return rest;
    }

    pbi::testing::TempDir dir_{"core"};  // first: it outlives the core
    InterpretConfig config_;
    std::unique_ptr<store::ProgramLibrary> library_;
    Out out_;
    int64_t wall_ = 1'800'000'000 * kSecond;
    std::unique_ptr<Core> core_;
    RobotFeed feed_;
    int said_ = 0;
};

TEST(Echoes, AWrittenSampleComesBackOnceAndOnlyTheNewestAreKept)
{
    Echoes<msg::SuggestionResponse> e(2);
    msg::SuggestionResponse a, b, c;
    a.suggestion_id("a");
    b.suggestion_id("b");
    c.suggestion_id("c");
    e.wrote(a);
    e.wrote(b);
    EXPECT_EQ(e.waiting(), 2u);
    EXPECT_TRUE(e.echo(b));   // in any order
    EXPECT_FALSE(e.echo(b));  // once
    msg::SuggestionResponse other = a;
    other.responder("gui");  // equal in every field, or not its own
    EXPECT_FALSE(e.echo(other));
    e.wrote(b);
    e.wrote(c);  // keeps 2: a is forgotten
    EXPECT_FALSE(e.echo(a));
    EXPECT_TRUE(e.echo(b));
    EXPECT_TRUE(e.echo(c));
    EXPECT_EQ(e.waiting(), 0u);
}

TEST_F(CoreTest, StartPublishesTheLibraryAndRestoresTheModels)
{
    make();
    teach();
    core_.reset();
    out_ = Out();
    Core& core = make();  // a restart
    ASSERT_EQ(out_.programs.size(), 2u);
    EXPECT_EQ(out_.programs[0].name(), "corner");
    EXPECT_EQ(out_.programs[1].name(), "tour");
    EXPECT_NE(core.seam()->monitor("cye")->model("tour"), nullptr);
    EXPECT_TRUE(core.wants_robot_samples());
}

TEST_F(CoreTest, TheOwnSuggestionReachesTheInterpreterOnceAndYesReachesTheSeamAfterItsLine)
{
    make();
    teach();
    drive_until_suggested(77);
    ASSERT_EQ(out_.suggestions.size(), 1u);
    const msg::Suggestion s = out_.suggestions[0];
    EXPECT_EQ(s.suggestion_id().rfind("t-gtour#", 0), 0u) << s.suggestion_id();
    out_.log.clear();
    out_.lines.clear();
    say("accept", "yes");
    // The interpreter answers the suggestion it was handed; the seam then runs the rest.
    ASSERT_EQ(out_.responses.size(), 1u);
    EXPECT_EQ(out_.responses[0].suggestion_id(), s.suggestion_id());
    EXPECT_EQ(out_.responses[0].responder(), "voice");
    EXPECT_EQ(out_.log, (std::vector<std::string>{"response", "interpretation", "request", "interpretation"}));
    EXPECT_EQ(out_.lines[0].summary(), "accepted suggestion " + s.suggestion_id() + " (program tour)");
    ASSERT_EQ(out_.requests.size(), 1u);
    EXPECT_EQ(out_.requests[0].source(), "suggestion");
    EXPECT_EQ(out_.requests[0].primitives(), s.remaining());
    EXPECT_EQ(out_.lines[1].request_id(), out_.requests[0].request_id());
    EXPECT_NE(out_.lines[1].summary().find("accepted by voice"), std::string::npos) << out_.lines[1].summary();
    // Both come back through the service's own readers: passed over. The suggestion does
    // not open again (a second "yes" answers nothing), the answer runs nothing twice.
    handle(s);
    handle(out_.responses[0]);
    say("accept", "yes");
    EXPECT_EQ(out_.responses.size(), 1u);
    EXPECT_EQ(out_.lines.back().reason(), "'yes' but no suggestion is open");
    EXPECT_EQ(out_.requests.size(), 1u);
    // A GUI's answer to the same suggestion: answered already.
    msg::SuggestionResponse gui = out_.responses[0];
    gui.responder("gui");
    handle(gui);
    EXPECT_EQ(out_.requests.size(), 1u);
}

TEST_F(CoreTest, AnotherProcessesSuggestionIsAnsweredAndTheAnswerReachesTheSeam)
{
    make();
    suggested_elsewhere("sug-7");
    say("accept", "yes");
    ASSERT_EQ(out_.responses.size(), 1u);
    EXPECT_EQ(out_.responses[0].suggestion_id(), "sug-7");
    EXPECT_EQ(out_.responses[0].answer(), msg::SUGGESTION_ACCEPT);
    EXPECT_TRUE(out_.requests.empty());  // the seam never issued sug-7: nothing runs
}

// Declined, the program stays suppressed for the rest of the drive (a twin Core shows it)
// unless the user gives a command: the interpreter's request is the seam's user activity.
TEST_F(CoreTest, AUsersCommandEndsTheSuppressionOfADeclinedProgram)
{
    std::size_t after_decline[2] = {0, 0};
    // Suppression alone: a decline here does not also raise the program's threshold, the
    // last primitive alone is worth offering, and an offer needs no travel (the end of the
    // drive is the robot standing at T2); the Monitor's own tests cover those rules.
    config_.seam.monitor.answer_step = 0;
    config_.seam.monitor.min_remaining = 1;
    config_.seam.monitor.min_travel = 0;
    for (const bool command : {false, true}) {
        core_.reset();
        fs::remove(config_.library);
        fs::remove(config_.seam.models_file);
        out_ = Out();
        feed_ = RobotFeed();
        make();
        teach();
        const std::vector<Observation> rest = drive_until_suggested(78);
        ASSERT_FALSE(out_.suggestions.empty());
        msg::SuggestionResponse no;
        no.robot_id("cye");
        no.suggestion_id(out_.suggestions.back().suggestion_id());
        no.answer(msg::SUGGESTION_DECLINE);
        no.responder("gui");
        handle(no);
        EXPECT_EQ(out_.lines.back().summary().rfind("declined suggestion " + no.suggestion_id(), 0), 0u);
        const std::size_t before = out_.suggestions.size();
        const std::size_t half = rest.size() / 2;
        feed_.drive(to_core(), {rest.begin(), rest.begin() + static_cast<long>(half)});
        if (command) {
            say("vacuum", "vacuum on");
            ASSERT_EQ(out_.requests.back().task(), "Vacuum");
        }
        feed_.drive(to_core(), {rest.begin() + static_cast<long>(half), rest.end()});
        after_decline[command] = out_.suggestions.size() - before;
    }
    EXPECT_EQ(after_decline[0], 0u) << "suppressed without a command";
    EXPECT_GT(after_decline[1], 0u) << "the command did not end the suppression";
}

TEST_F(CoreTest, AProgramCommandChangesTheLibraryAndTheSeamsPrograms)
{
    Core& core = make();
    save("tour", tour());
    EXPECT_EQ(out_.log, (std::vector<std::string>{"program", "settle", "interpretation"}));
    EXPECT_EQ(out_.lines.back().summary(), "saved program tour rev 1");
    EXPECT_EQ(out_.lines.back().command_id(), "save-tour");
    EXPECT_EQ(store::ProgramLibrary::read(config_.library).count("tour"), 1u);
    // The seam follows a run of it: it is in the seam's library.
    handle(status("cye", {task("r1", "tour", 3)}));
    EXPECT_TRUE(core.seam()->monitor("cye")->running("tour"));
    msg::ProgramCommand del;
    del.command_id("del-tour");
    del.action(msg::PROGRAM_DELETE);
    del.target().name("tour");
    handle(del);
    EXPECT_EQ(out_.removed, (std::vector<std::string>{"tour"}));
    EXPECT_EQ(core.library().programs().count("tour"), 0u);
}

TEST_F(CoreTest, KeptAdjustmentsAreSavedByTheKeeperAtOnce)
{
    make();
    save("one", {msg::primitive_call("Goto", {msg::point_parameter("position", 1, 0)}),
                 msg::primitive_call("Goto", {msg::point_parameter("position", 4, 0)})});
    say("execute_program", "execute program one");
    ASSERT_EQ(out_.requests.size(), 1u);
    const std::string exec = out_.requests[0].request_id();
    EXPECT_EQ(exec.rfind("t-", 0), 0u);
    msg::TaskSummary t = task(exec, "one", 2);
    t.next_primitive(1);
    handle(status("cye", {t}));
    // The user waives the robot back during the second Goto: a Move, noted as an adjustment.
    msg::GestureEvent g;
    g.event_id("waive");
    g.symbol("WVB");
    g.start_time(wall_ - kSecond);
    g.end_time(wall_ - 500'000'000);
    g.parameters({msg::word_parameter("class", "Waive"), msg::word_parameter("direction", "backward"),
                  msg::scalar_parameter("speed", 0.2)});
    handle(g);
    ASSERT_EQ(out_.requests.size(), 2u);
    ASSERT_EQ(out_.requests[1].task(), "Move");
    handle(status("cye", {task(out_.requests[1].request_id())}, {t}, {}, out_.requests[1].request_id(),
                  msg::ARBITRATION_PREEMPTION));
    handle(status("cye", {}));  // the program ended
    out_.log.clear();
    out_.lines.clear();
    say("complete", "complete program one");
    EXPECT_EQ(out_.log, (std::vector<std::string>{"interpretation", "program", "settle", "interpretation"}));
    ASSERT_EQ(out_.lines.size(), 2u);
    EXPECT_EQ(out_.lines[0].summary(), "keeping 1 adjustments of program one: 3 primitives");
    EXPECT_EQ(out_.lines[1].summary(), "saved program one rev 2");
    EXPECT_EQ(out_.lines[1].command_id(), "t-keep-1");
    EXPECT_EQ(out_.programs.back().revision(), 2u);
    EXPECT_EQ(out_.programs.back().author(), "voice");
    const msg::Program stored = store::ProgramLibrary::read(config_.library).at("one");
    EXPECT_EQ(stored.revision(), 2u);
    ASSERT_EQ(stored.primitives().size(), 3u);
    EXPECT_EQ(stored.primitives()[1].primitive(), "Move");
}

TEST_F(CoreTest, WithIntentionOffThereIsNoSeam)
{
    config_.intention = false;
    Core& core = make();
    EXPECT_EQ(core.seam(), nullptr);
    EXPECT_FALSE(core.wants_robot_samples());
    handle(state("cye", 1, 0, 0));
    handle(primitive("cye", "r1", 0, msg::PRIMITIVE_RUNNING, 1));
    EXPECT_EQ(out_.trellises, 0u);
    suggested_elsewhere("sug-1");
    say("accept", "yes");
    ASSERT_EQ(out_.responses.size(), 1u);
    EXPECT_EQ(out_.responses[0].suggestion_id(), "sug-1");
}

}  // namespace
}  // namespace pbi::interpret_service
