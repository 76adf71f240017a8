// base::replace_file on the real disk and under every fault FaultyFileSystem injects: the
// old contents survive each failure, the error names the path and the reason, no temporary
// is left behind except by a crash, and the next start removes that one.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "base/file_system.hpp"
#include "temp_dir.hpp"

namespace pbi::base {
namespace {

namespace fs = std::filesystem;
using Fault = FaultyFileSystem::Fault;

class FileSystemTest : public ::testing::Test {
protected:

    // Read with the standard library, not with the code under test.
    std::string on_disk() const
    {
        std::ifstream in(file_, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        return s.str();
    }
    std::size_t entries() const { return dir_.entries(); }
    std::string tmp() const { return file_ + ".tmp." + std::to_string(::getpid()); }

    const testing::TempDir dir_{"base"};
    const std::string file_ = dir_.file("models.bin");
};

TEST_F(FileSystemTest, ReplaceWritesThenReplacesAndLeavesNoTemporary)
{
    FileSystem& disk = posix_file_system();
    ASSERT_TRUE(replace_file(disk, file_, "first"));
    ASSERT_TRUE(replace_file(disk, file_, std::string(100000, 'x')));
    EXPECT_EQ(on_disk(), std::string(100000, 'x'));
    EXPECT_EQ(entries(), 1u);
    auto back = disk.read_file(file_);
    ASSERT_TRUE(back);
    ASSERT_TRUE(back->has_value());
    EXPECT_EQ(back->value().size(), 100000u);
}

TEST_F(FileSystemTest, AnAbsentFileIsNoValueAndAnUnreadableOneIsAnErrorNamingIt)
{
    auto absent = posix_file_system().read_file(file_);
    ASSERT_TRUE(absent);
    EXPECT_FALSE(absent->has_value());
    auto dir = posix_file_system().read_file(dir_.path().string());  // a directory cannot be read as a file
    ASSERT_FALSE(dir);
    EXPECT_EQ(dir.error().message(), dir_.path().string() + ": cannot read: Is a directory");
}

TEST_F(FileSystemTest, EveryFaultBeforeTheRenameKeepsTheOldContents)
{
    FaultyFileSystem disk;
    ASSERT_TRUE(replace_file(disk, file_, "old"));
    const struct {
        Fault fault;
        std::string message;
    } cases[] = {
        {Fault::kShortWrite, tmp() + ": write failed: No space left on device"},
        {Fault::kFailedSync, tmp() + ": fsync failed: Input/output error"},
        {Fault::kFailedRename, file_ + ": rename failed: Invalid cross-device link"},
    };
    for (const auto& c : cases) {
        disk.arm(c.fault);
        const Status s = replace_file(disk, file_, "new contents");
        ASSERT_FALSE(s);
        EXPECT_EQ(s.error().message(), c.message);
        EXPECT_EQ(disk.armed(), Fault::kNone);  // it fired
        EXPECT_EQ(on_disk(), "old");
        EXPECT_EQ(entries(), 1u) << "a temporary was left after " << c.message;
    }
    EXPECT_EQ(disk.fired(), 3u);
    ASSERT_TRUE(replace_file(disk, file_, "new contents"));  // the disk is well again
    EXPECT_EQ(on_disk(), "new contents");
}

TEST_F(FileSystemTest, ACrashBeforeTheRenameLeavesTheOldFileAndATemporaryTheNextStartRemoves)
{
    FaultyFileSystem disk;
    ASSERT_TRUE(replace_file(disk, file_, "old"));
    disk.arm(Fault::kCrashBeforeRename);
    EXPECT_THROW((void)replace_file(disk, file_, "new contents"), FaultyFileSystem::SimulatedCrash);
    EXPECT_EQ(on_disk(), "old");
    ASSERT_TRUE(fs::exists(tmp()));
    {
        std::ifstream in(tmp(), std::ios::binary);
        std::string left((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        EXPECT_EQ(left, "new contents");  // written and synced, never renamed
    }
    std::ofstream(dir_.path() / "models.binary.tmp.1") << "not ours";  // another file's prefix
    ASSERT_TRUE(remove_stale_temporaries(disk, file_));
    EXPECT_FALSE(fs::exists(tmp()));
    EXPECT_TRUE(fs::exists(dir_.path() / "models.binary.tmp.1"));
    EXPECT_EQ(entries(), 2u);
}

TEST_F(FileSystemTest, AFileInADirectoryThatDoesNotExistFailsNamingTheTemporary)
{
    const std::string missing = (dir_.path() / "no" / "such.bin").string();
    const Status s = replace_file(posix_file_system(), missing, "x");
    ASSERT_FALSE(s);
    EXPECT_EQ(s.error().message(), missing + ".tmp." + std::to_string(::getpid()) + ": cannot create: No such file or directory");
}

}  // namespace
}  // namespace pbi::base
