// The program library's one writer (pbi/program/command in, pbi/program/library out):
// ProgramCommands from the arbiter (what it recorded), the GUI and `pbi program` change
// the store::ProgramLibrary on disk first, then the library topic, then an Interpretation
// answers the command (command_id) with "saved program one rev 2" or the reason.
//   PROGRAM_SAVE    target stored; revision +1 when the name exists
//   PROGRAM_DELETE  target.name removed: its instance disposed
//   PROGRAM_RENAME  target.name becomes new_name: the old instance disposed, the new published
// A refused command (unknown program, a write that failed) changes nothing.
#pragma once

#include <cstdint>
#include <string>

#include <pbi_idl/pbi.h>

#include "store/library.hpp"

namespace pbi::interpretation {

class LibraryOutputs {
public:
    virtual ~LibraryOutputs() = default;
    virtual void program(const msg::Program& p) = 0;          // write on pbi/program/library
    virtual void program_removed(const std::string& name) = 0;  // dispose its instance
    virtual void interpretation(const msg::Interpretation& i) = 0;
    // Before a change is reported: what was written so far has reached the library's
    // readers (within a bound), so "execute program X" said after the line finds X.
    virtual void settle() {}
};

class LibraryKeeper {
public:
    // `library` is borrowed for the keeper's lifetime.
    LibraryKeeper(store::ProgramLibrary& library, LibraryOutputs& out, std::string id_prefix = "library-");

    // Every stored program on the library topic (at start; late joiners get them by QoS).
    void publish_all();
    void on_command(const msg::ProgramCommand& c, int64_t now_ns);
    // PROGRAM_SAVE by a plain call, for the process that owns the keeper (pbi-interpret's
    // own "save program"): `source` is the author when `p` names none, and the answer
    // names `command_id`.
    void save(msg::Program p, const std::string& source, const std::string& command_id, int64_t now_ns);
    const store::ProgramLibrary& library() const { return library_; }

private:
    void answer(const std::string& command_id, bool ok, const std::string& text, int64_t now);

    store::ProgramLibrary& library_;
    LibraryOutputs& out_;
    std::string prefix_;
    uint64_t seq_ = 0;
};

}  // namespace pbi::interpretation
