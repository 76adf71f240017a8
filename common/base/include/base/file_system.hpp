// The files PBI keeps (the program library, the intention models, the HMM model files,
// the recorded fixtures' baselines) are written through a FileSystem, so that a test can
// make the disk fail at any step: the Env of LevelDB, cut down to what PBI does.
//
// One durability rule, replace_file(): the new contents go to "<path>.tmp.<pid>", which
// is fsynced, renamed over <path>, and the directory fsynced. A crash at any moment (kill
// -9, power loss after the fsyncs) leaves the old contents or the new, never a mix or
// nothing; a failure at any step leaves the old contents and removes the temporary.
//
//   base::Status s = base::replace_file(base::posix_file_system(), "library.pb", bytes);
//   if (!s) log(s.error().message());   // "library.pb.tmp.42: fsync failed: Input/output error"
//
// Every error message names the path and the system's reason.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.hpp"

namespace pbi::base {

class FileSystem {
public:
    virtual ~FileSystem() = default;

    // Creates or truncates `path` and writes all of `data` (not yet durable).
    virtual Status write_file(const std::string& path, std::string_view data) = 0;
    // Makes what was written to `path` durable (fsync).
    virtual Status sync_file(const std::string& path) = 0;
    // Renames `from` over `to` (atomic on one file system).
    virtual Status rename(const std::string& from, const std::string& to) = 0;
    // Makes the directory's entries durable (fsync of the directory), after a rename.
    virtual Status sync_dir(const std::string& dir) = 0;
    // Removes `path`; absent is not an error.
    virtual Status remove(const std::string& path) = 0;
    // The whole file; nullopt when it does not exist (an unreadable one is an Error).
    virtual Expected<std::optional<std::string>> read_file(const std::string& path) = 0;
    // The names (not paths) in `dir`; an absent directory has none.
    virtual Expected<std::vector<std::string>> list(const std::string& dir) = 0;
};

// The real one. Thread-safe (it keeps no state).
FileSystem& posix_file_system();

// The one atomic replace (see the top of this file).
Status replace_file(FileSystem& fs, const std::string& path, std::string_view data);

// Removes "<path>.tmp.*" left by writers that died before their rename.
Status remove_stale_temporaries(FileSystem& fs, const std::string& path);

// For tests: the POSIX file system with one fault armed at a time, so that each store can
// be shown to keep its old contents when the disk fails at any step of a save.
class FaultyFileSystem : public FileSystem {
public:
    enum class Fault {
        kNone,
        kShortWrite,          // write_file stores the first half of the data, then fails (ENOSPC)
        kFailedSync,          // sync_file fails (EIO) after the data was written
        kCrashBeforeRename,   // rename throws SimulatedCrash: nothing after it runs
        kFailedRename,        // rename fails (EXDEV)
    };
    // What a process that died at kCrashBeforeRename would have left on disk, unwound.
    struct SimulatedCrash {
        std::string at;  // the path being renamed
    };

    // Arms `fault` for the next call that it applies to; it then disarms itself.
    void arm(Fault fault) { armed_ = fault; }
    Fault armed() const { return armed_; }
    // How many faults fired since construction.
    uint64_t fired() const { return fired_; }

    Status write_file(const std::string& path, std::string_view data) override;
    Status sync_file(const std::string& path) override;
    Status rename(const std::string& from, const std::string& to) override;
    Status sync_dir(const std::string& dir) override { return posix_file_system().sync_dir(dir); }
    Status remove(const std::string& path) override { return posix_file_system().remove(path); }
    Expected<std::optional<std::string>> read_file(const std::string& path) override
    {
        return posix_file_system().read_file(path);
    }
    Expected<std::vector<std::string>> list(const std::string& dir) override { return posix_file_system().list(dir); }

private:
    bool fire(Fault f);
    Fault armed_ = Fault::kNone;
    uint64_t fired_ = 0;
};

}  // namespace pbi::base
