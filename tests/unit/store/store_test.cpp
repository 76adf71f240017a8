// common/store: the library file round-trips every field, revisions count, a damaged file
// is refused without being overwritten, and kill -9 at random moments of a saving process
// (100+ times) never loses or damages a completed save.
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include <pbi_idl/parameters.hpp>

#include "process.hpp"
#include "store/library.hpp"
#include "temp_dir.hpp"
#include "thrown.hpp"

namespace pbi::store {
namespace {

// "p<i % 7>" (spelled out: GCC 12 -Wrestrict false positive on "p" + std::to_string).
std::string name_of(long i)
{
    std::string n = "p";
    n += std::to_string(i % 7);
    return n;
}

namespace fs = std::filesystem;
using namespace std::chrono_literals;

class StoreTest : public ::testing::Test {
protected:
    const testing::TempDir tmp_{"store"};
    const fs::path& dir_ = tmp_.path();
};

msg::Program sample(const std::string& name)
{
    msg::Program p;
    p.name(name);
    p.robot_kind("mobile-vacuum");
    p.author("test");
    msg::Parameter corners;
    corners.name("corners");
    corners.kind(msg::PARAMETER_POINTS);
    msg::Point3 a, b;
    a.x(1.5);
    a.y(-2.25);
    a.z(0.125);
    b.x(3);
    corners.points({a, b});
    msg::Parameter vec;
    vec.name("joints");
    vec.kind(msg::PARAMETER_VECTOR);
    vec.values({0.1, -0.2, 0.3});
    p.primitives({msg::primitive_call("Goto", {msg::point_parameter("position", 1.2, 0.4)}),
                  msg::primitive_call("Vacuum", {msg::word_parameter("state", "on")}),
                  msg::primitive_call("Move", {msg::scalar_parameter("velocity", 0.3), vec, corners}),
                  msg::primitive_call("GoHome")});
    return p;
}

TEST_F(StoreTest, RoundTripsEveryFieldThroughTheFile)
{
    const fs::path file = dir_ / "sub" / "programs.pb";
    {
        ProgramLibrary lib(file);
        EXPECT_TRUE(lib.programs().empty());
        const msg::Program saved = lib.save(sample("one"), 1000).value();
        EXPECT_EQ(saved.revision(), 1u);
        EXPECT_EQ(saved.created(), 1000);
        EXPECT_EQ(saved.modified(), 1000);
    }
    ProgramLibrary again(file);
    ASSERT_NE(again.find("one"), nullptr);
    msg::Program expect = sample("one");
    expect.revision(1);
    expect.created(1000);
    expect.modified(1000);
    EXPECT_EQ(*again.find("one"), expect);  // fastddsgen types compare every field
}

TEST_F(StoreTest, SavingAnExistingNameIsANewRevisionKeepingCreated)
{
    ProgramLibrary lib(dir_ / "programs.pb");
    ASSERT_TRUE(lib.save(sample("one"), 10));
    const msg::Program second = lib.save(sample("one"), 20).value();
    EXPECT_EQ(second.revision(), 2u);
    EXPECT_EQ(second.created(), 10);
    EXPECT_EQ(second.modified(), 20);
    const msg::Program renamed = lib.rename("one", "kitchen", 30).value();
    EXPECT_EQ(renamed.revision(), 3u);
    EXPECT_EQ(lib.names(), std::vector<std::string>{"kitchen"});
    EXPECT_EQ(ProgramLibrary::read(dir_ / "programs.pb").count("kitchen"), 1u);
    ASSERT_TRUE(lib.remove("kitchen"));
    EXPECT_TRUE(ProgramLibrary::read(dir_ / "programs.pb").empty());
}

TEST_F(StoreTest, ErrorsNameTheProgramAndChangeNothing)
{
    ProgramLibrary lib(dir_ / "programs.pb");
    ASSERT_TRUE(lib.save(sample("one"), 1));
    ASSERT_TRUE(lib.save(sample("two"), 2));
    const base::Status removed = lib.remove("three");
    ASSERT_FALSE(removed);
    EXPECT_EQ(removed.error().message(), "no program 'three'");
    const auto renamed = lib.rename("one", "two", 3);
    ASSERT_FALSE(renamed);
    EXPECT_EQ(renamed.error().message(), "rename 'one': a program 'two' exists");
    EXPECT_EQ(ProgramLibrary::read(dir_ / "programs.pb").size(), 2u);
}

TEST_F(StoreTest, ADamagedFileIsRefusedAndLeftAlone)
{
    const fs::path file = dir_ / "programs.pb";
    std::ofstream(file) << "this is not protobuf \xff\xff\xff";
    const auto before = fs::file_size(file);
    const std::string refused = testing::thrown<StoreError>([&] { ProgramLibrary lib(file); });
    EXPECT_NE(refused.find(file.string()), std::string::npos) << refused;
    EXPECT_EQ(fs::file_size(file), before);
}

TEST_F(StoreTest, AFailedWriteLosesNothing)
{
    const fs::path file = dir_ / "programs.pb";
    ProgramLibrary lib(file);
    ASSERT_TRUE(lib.save(sample("one"), 1));
    // A directory where the temporary file goes: the write fails (even for root).
    fs::create_directory(file.string() + ".tmp." + std::to_string(::getpid()));
    EXPECT_FALSE(lib.save(sample("two"), 2));
    EXPECT_FALSE(lib.remove("one"));
    EXPECT_EQ(lib.names(), std::vector<std::string>{"one"});
    EXPECT_EQ(ProgramLibrary::read(file).size(), 1u);
}

// The disk failing at each step of a save (base::FaultyFileSystem): the save answers an
// error naming the file, memory and disk keep the library as it was, and a crash
// before the rename is recovered by the next start.
TEST_F(StoreTest, ADiskThatFailsAtAnyStepOfASaveLosesNothing)
{
    using Fault = base::FaultyFileSystem::Fault;
    const fs::path file = dir_ / "programs.pb";
    base::FaultyFileSystem disk;
    ProgramLibrary lib(file, disk);
    ASSERT_TRUE(lib.save(sample("one"), 1));
    for (const Fault f : {Fault::kShortWrite, Fault::kFailedSync, Fault::kFailedRename}) {
        disk.arm(f);
        const auto saved = lib.save(sample("two"), 2);
        ASSERT_FALSE(saved);
        const std::string refused = saved.error().message();
        EXPECT_NE(refused.find(file.string()), std::string::npos) << "the save on a failing disk: " << refused;
        EXPECT_EQ(lib.names(), std::vector<std::string>{"one"});
        EXPECT_EQ(ProgramLibrary::read(file).size(), 1u);
    }
    disk.arm(Fault::kCrashBeforeRename);
    EXPECT_THROW((void)lib.rename("one", "kitchen", 3), base::FaultyFileSystem::SimulatedCrash);
    const ProgramLibrary restarted(file);  // the next start, on the real disk
    EXPECT_EQ(restarted.names(), std::vector<std::string>{"one"});
    EXPECT_EQ(tmp_.entries(), 1u);  // the crash's temporary was removed
    EXPECT_EQ(disk.fired(), 4u);
}

// What pbi-store-saver stores at save i (saver.cpp), checked point by point.
bool is_save(const msg::Program& p, long i)
{
    const long n = 50 + (i * 37) % 200;
    if (p.name() != name_of(i) || static_cast<long>(p.primitives().size()) != n || p.modified() != i) {
        return false;
    }
    for (long k = 0; k < n; ++k) {
        const auto& c = p.primitives()[static_cast<std::size_t>(k)];
        if (c.primitive() != "Goto" || c.parameters().size() != 1 || c.parameters()[0].points().size() != 1 ||
            c.parameters()[0].points()[0].x() != double(i) || c.parameters()[0].points()[0].y() != double(k)) {
            return false;
        }
    }
    return true;
}

TEST_F(StoreTest, KillNineDuringSavesNeverLosesACompletedSave)
{
    const fs::path file = dir_ / "programs.pb";
    std::mt19937 rng(20261213);
    std::uniform_int_distribution<int> delay_us(0, 30000);
    std::map<std::string, long> last;            // per name: the last save reported done
    std::map<std::string, unsigned> revision;    // per name: its revision then
    long next = 0;
    int kills_mid_run = 0;
    for (int round = 0; round < 120; ++round) {
        {
            testing::Process saver({testing::bin_dir() + "/pbi-store-saver", file.string(), std::to_string(next)});
            long reported = next - 1;
            // Four rounds in five let it save once first (a save takes milliseconds with
            // its fsyncs), then kill at a random moment; the fifth kills it at a random
            // moment of its start.
            if (round % 5 != 4) {
                auto first = saver.read_line(10s);
                ASSERT_TRUE(first && first->rfind("saved ", 0) == 0) << "round " << round;
                reported = std::stol(first->substr(6));
            }
            std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
            saver.signal(SIGKILL);
            ASSERT_EQ(saver.wait(10s), std::optional<int>(128 + SIGKILL));
            while (auto line = saver.read_line(2s)) {
                ASSERT_EQ(line->rfind("saved ", 0), 0u) << *line;
                reported = std::stol(line->substr(6));
            }
            kills_mid_run += reported >= next ? 1 : 0;
            // Saves next..reported completed; reported + 1 may have completed unreported.
            std::map<std::string, msg::Program> lib;
            ASSERT_NO_THROW(lib = ProgramLibrary::read(file)) << "round " << round;
            for (long i = next; i <= reported; ++i) {
                last[name_of(i)] = i;
                ++revision[name_of(i)];
            }
            const long maybe = reported + 1;
            const std::string maybe_name = name_of(maybe);
            for (const auto& [name, i] : last) {
                ASSERT_TRUE(lib.count(name)) << "round " << round << ": " << name << " lost";
                const msg::Program& p = lib.at(name);
                if (name == maybe_name && is_save(p, maybe)) {
                    last[name] = maybe;  // the unreported save made it to disk
                    ++revision[name];
                    reported = maybe;
                } else {
                    ASSERT_TRUE(is_save(p, i)) << "round " << round << ": " << name << " is not save " << i;
                }
                EXPECT_EQ(p.revision(), revision[name]) << name;
            }
            for (const auto& [name, p] : lib) {
                if (!last.count(name)) {
                    ASSERT_TRUE(name == maybe_name && is_save(p, maybe))
                        << "round " << round << ": the library holds " << name << ", which no save made";
                    last[name] = maybe;
                    revision[name] = 1;
                    reported = maybe;
                }
            }
            next = reported + 1;
        }
    }
    // Most rounds are killed after some saves, so the check above ran on real data.
    EXPECT_GE(kills_mid_run, 96);
    EXPECT_GE(last.size(), 7u);
}

}  // namespace
}  // namespace pbi::store
