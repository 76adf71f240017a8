// The library keeper: saves are revisions, deletes and renames answer by command id,
// errors name the program and change nothing.
#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "interpretation/library_keeper.hpp"
#include "temp_dir.hpp"

namespace pbi::interpretation {
namespace {

struct Recorder : LibraryOutputs {
    std::vector<msg::Program> programs;
    std::vector<std::string> removed;
    std::vector<msg::Interpretation> answers;
    void program(const msg::Program& p) override { programs.push_back(p); }
    void program_removed(const std::string& n) override { removed.push_back(n); }
    void interpretation(const msg::Interpretation& i) override
    {
        answers.push_back(i);
        order += 'A';
    }
    void settle() override { order += 'S'; }
    std::string order;  // 'S' for each settle, 'A' for each answer
};

msg::ProgramCommand command(const std::string& id, msg::ProgramAction a, const std::string& name,
                            const std::string& new_name = "")
{
    msg::ProgramCommand c;
    c.command_id(id);
    c.action(a);
    msg::Program p;
    p.name(name);
    p.primitives({msg::primitive_call("Goto", {msg::point_parameter("position", 1, 2)})});
    c.target(p);
    c.new_name(new_name);
    c.source("arbiter");
    return c;
}

// A keeper of the library in a folder of the test's own, and what it emits.
struct Kept {
    testing::TempDir dir{"keeper"};
    store::ProgramLibrary lib{dir.path() / "programs.pb"};
    Recorder out;
    LibraryKeeper keeper{lib, out};
};

TEST(LibraryKeeper, SaveDeleteRenameAnswerByCommandId)
{
    Kept k;
    auto& [dir, lib, out, keeper] = k;
    keeper.on_command(command("c1", msg::PROGRAM_SAVE, "one"), 100);
    keeper.on_command(command("c2", msg::PROGRAM_SAVE, "one"), 200);
    ASSERT_EQ(out.answers.size(), 2u);
    EXPECT_EQ(out.answers[1].summary(), "saved program one rev 2");
    EXPECT_EQ(out.answers[1].command_id(), "c2");
    EXPECT_TRUE(out.answers[1].understood());
    ASSERT_EQ(out.programs.size(), 2u);
    EXPECT_EQ(out.programs[1].revision(), 2u);
    EXPECT_EQ(out.programs[1].created(), 100);
    EXPECT_EQ(out.programs[1].author(), "arbiter");
    EXPECT_EQ(store::ProgramLibrary::read(dir.file("programs.pb")).at("one").revision(), 2u);

    keeper.on_command(command("c3", msg::PROGRAM_DELETE, "nine"), 300);
    EXPECT_FALSE(out.answers.back().understood());
    EXPECT_EQ(out.answers.back().reason(), "no program 'nine'");
    keeper.on_command(command("c4", msg::PROGRAM_RENAME, "one", "kitchen"), 400);
    EXPECT_EQ(out.answers.back().summary(), "renamed program one to kitchen rev 3");
    EXPECT_EQ(out.removed, std::vector<std::string>{"one"});
    EXPECT_EQ(out.programs.back().name(), "kitchen");
    keeper.on_command(command("c5", msg::PROGRAM_DELETE, "kitchen"), 500);
    EXPECT_EQ(out.answers.back().summary(), "deleted program kitchen");
    EXPECT_TRUE(store::ProgramLibrary::read(dir.file("programs.pb")).empty());
    keeper.on_command(command("c6", msg::PROGRAM_SAVE, ""), 600);
    EXPECT_EQ(out.answers.back().reason(), "save: the program has no name");
}

TEST(LibraryKeeper, ASaveByCallIsASaveCommand)
{
    Kept k;
    auto& [dir, lib, out, keeper] = k;
    msg::Program p = command("-", msg::PROGRAM_SAVE, "one").target();
    keeper.save(p, "interpret", "keep-1", 100);
    p.author("anna");
    keeper.save(p, "interpret", "keep-2", 200);
    ASSERT_EQ(out.programs.size(), 2u);
    EXPECT_EQ(out.programs[0].author(), "interpret");  // the source, when the program names none
    EXPECT_EQ(out.programs[1].author(), "anna");
    EXPECT_EQ(out.programs[1].revision(), 2u);
    EXPECT_EQ(out.answers.back().command_id(), "keep-2");
    EXPECT_EQ(out.answers.back().summary(), "saved program one rev 2");
    EXPECT_EQ(out.order, "SASA");
    keeper.save(msg::Program(), "interpret", "keep-3", 300);
    EXPECT_EQ(out.answers.back().reason(), "save: the program has no name");
    EXPECT_EQ(store::ProgramLibrary::read(dir.file("programs.pb")).at("one").revision(), 2u);
}

// A change is reported only after the library's writes have settled with its readers;
// a refused command and the start-up publication wait for nothing.
TEST(LibraryKeeper, ChangesSettleBeforeTheyAreReported)
{
    Kept k;
    auto& [dir, lib, out, keeper] = k;
    keeper.on_command(command("c1", msg::PROGRAM_SAVE, "one"), 100);
    keeper.on_command(command("c2", msg::PROGRAM_RENAME, "one", "two"), 200);
    keeper.on_command(command("c3", msg::PROGRAM_DELETE, "nope"), 300);
    keeper.on_command(command("c4", msg::PROGRAM_DELETE, "two"), 400);
    keeper.publish_all();
    EXPECT_EQ(out.order, "SASAASA");
}

}  // namespace
}  // namespace pbi::interpretation
