#include "interpretation/library_keeper.hpp"

namespace pbi::interpretation {

LibraryKeeper::LibraryKeeper(store::ProgramLibrary& library, LibraryOutputs& out, std::string id_prefix)
    : library_(library), out_(out), prefix_(std::move(id_prefix))
{
}

void LibraryKeeper::publish_all()
{
    for (const auto& [name, p] : library_.programs()) {
        out_.program(p);
    }
}

void LibraryKeeper::answer(const std::string& command_id, bool ok, const std::string& text, int64_t now)
{
    if (ok) {
        out_.settle();
    }
    msg::Interpretation i;
    i.interpretation_id(prefix_ + std::to_string(++seq_));
    i.stamp(now);
    i.understood(ok);
    i.rule("program_command");
    (ok ? i.summary(text) : i.reason(text));
    i.command_id(command_id);
    out_.interpretation(i);
}

void LibraryKeeper::on_command(const msg::ProgramCommand& c, int64_t now)
{
    const std::string& name = c.target().name();
    switch (c.action()) {
    case msg::PROGRAM_SAVE:
        save(c.target(), c.source(), c.command_id(), now);
        return;
    case msg::PROGRAM_DELETE:
        if (const base::Status s = library_.remove(name); !s) {
            answer(c.command_id(), false, s.error().message(), now);
            return;
        }
        out_.program_removed(name);
        answer(c.command_id(), true, "deleted program " + name, now);
        return;
    case msg::PROGRAM_RENAME: {
        const auto renamed = library_.rename(name, c.new_name(), now);
        if (!renamed) {
            answer(c.command_id(), false, renamed.error().message(), now);
            return;
        }
        out_.program_removed(name);
        out_.program(*renamed);
        answer(c.command_id(), true,
               "renamed program " + name + " to " + renamed->name() + " rev " + std::to_string(renamed->revision()), now);
        return;
    }
    }
    answer(c.command_id(), false, "unknown program action " + std::to_string(static_cast<int>(c.action())), now);
}

void LibraryKeeper::save(msg::Program p, const std::string& source, const std::string& command_id, int64_t now)
{
    if (p.author().empty()) {
        p.author(source);
    }
    const auto saved = library_.save(p, now);
    if (!saved) {
        answer(command_id, false, saved.error().message(), now);
        return;
    }
    out_.program(*saved);
    answer(command_id, true, "saved program " + saved->name() + " rev " + std::to_string(saved->revision()), now);
}

}  // namespace pbi::interpretation
