// The program library on disk: every Program in one protobuf file (proto/library.proto),
// replaced atomically (base::replace_file) on every change, so a crash at any moment
// leaves the library as it was before or after the change, every completed save intact.
// Memory changes only after the file is written: a failed write loses nothing stored.
//
//   store::ProgramLibrary lib("/var/lib/pbi/programs.pb");   // loads; throws StoreError
//   (a test passes a base::FaultyFileSystem as the second argument to make the disk fail)
//   auto saved = lib.save(program, now_ns);                  // revision +1 if the name exists
//   if (!saved) reply(saved.error().message());              // nothing changed
//   lib.remove("one"); lib.rename("one", "kitchen", now_ns);
// A change that cannot be made (an unknown name, a failed write) is answered with the
// reason as a base::Error, and changes nothing.
// Not thread-safe; one process writes a library file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <pbi_idl/pbi.h>

#include "base/file_system.hpp"
#include "base/status.hpp"

namespace pbi::store {

// A library that cannot be loaded or read (a damaged file); the message names the file
// and what went wrong.
class StoreError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class ProgramLibrary {
public:
    // Loads `file` (absent: an empty library; its directory is created on the first save).
    // A damaged file throws StoreError naming it; it is not overwritten.
    // `fs` is borrowed for the library's lifetime.
    explicit ProgramLibrary(std::filesystem::path file, base::FileSystem& fs = base::posix_file_system());

    // Stores `p`: a new name gets revision 1 and created = now; an existing name keeps its
    // created time and gets the stored revision + 1. modified = now. Returns what was stored.
    base::Expected<msg::Program> save(msg::Program p, int64_t now_ns);
    // "no program 'x'" when absent.
    base::Status remove(const std::string& name);
    // The program keeps its contents, gets revision + 1; an error when `from` is absent or
    // `to` exists or is empty.
    base::Expected<msg::Program> rename(const std::string& from, const std::string& to, int64_t now_ns);

    const std::map<std::string, msg::Program>& programs() const { return programs_; }
    const msg::Program* find(const std::string& name) const;
    std::vector<std::string> names() const;
    const std::filesystem::path& file() const { return file_; }

    // The file format on its own (for tools that read a library without owning it).
    static std::map<std::string, msg::Program> read(const std::filesystem::path& file,
                                                     base::FileSystem& fs = base::posix_file_system());
    static std::string encode(const std::map<std::string, msg::Program>& programs);
    static std::map<std::string, msg::Program> decode(const std::string& bytes, const std::string& origin);

private:
    // Writes `next` to the file and, once it is there, makes it the library.
    base::Status commit(std::map<std::string, msg::Program> next);

    std::filesystem::path file_;
    base::FileSystem& fs_;
    std::map<std::string, msg::Program> programs_;
};

}  // namespace pbi::store
