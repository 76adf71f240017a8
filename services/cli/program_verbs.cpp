#include "program_verbs.hpp"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <pbi_idl/pbi_reflect.hpp>

#include "bus/bus.hpp"
#include "interpretation/interpreter.hpp"
#include "store/library.hpp"

namespace pbi::cli {

namespace {

using namespace std::chrono_literals;

struct Options {
    std::string file;     // read the library file instead of the topic
    std::string name, new_name;
    double timeout = 5;   // s
    bool json = false;
};

// The programs on pbi/program/library, as a late joiner gets them.
struct LibraryView {
    std::mutex m;
    std::condition_variable cv;
    std::map<std::string, msg::Program> programs;
    int disposals = 0;
    long events = 0;  // samples and disposals so far
};

bus::Subscriber<msg::Program> watch(bus::Participant& bus, LibraryView& v)
{
    return bus.subscriber(bus::topics::kProgramLibrary, [&v](const msg::Program& p, const bus::SampleInfo& i) {
        std::lock_guard lock(v.m);
        if (i.valid_data) {
            v.programs[p.name()] = p;
        } else {
            ++v.disposals;
        }
        ++v.events;
        v.cv.notify_all();
    });
}

// The library: from --file, or from the topic (1 on no writer within the timeout).
std::optional<std::map<std::string, msg::Program>> load(const bus::BusConfig& config, const Options& o)
{
    if (!o.file.empty()) {
        try {
            return store::ProgramLibrary::read(o.file);
        } catch (const std::exception& e) {
            std::cerr << "pbi program: " << e.what() << '\n';
            return std::nullopt;
        }
    }
    bus::Participant bus(config);
    LibraryView v;
    auto sub = watch(bus, v);
    const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(o.timeout));
    if (!sub.wait_for_matched(1, timeout)) {
        std::cerr << "pbi program: nothing publishes " << bus::topics::kProgramLibrary.name
                  << " (is pbi-interpret running? --file reads the library file)\n";
        return std::nullopt;
    }
    // The stored programs (and disposals, in any order) arrive soon after matching: wait
    // up to a second for the first, then until nothing came for 300 ms.
    std::unique_lock lock(v.m);
    v.cv.wait_for(lock, 1s, [&] { return v.events > 0; });
    for (;;) {
        const long seen = v.events;
        if (!v.cv.wait_for(lock, 300ms, [&] { return v.events != seen; })) {
            break;
        }
    }
    return v.programs;
}

std::string names_of(const std::map<std::string, msg::Program>& lib)
{
    std::string s;
    for (const auto& [n, p] : lib) {
        s += (s.empty() ? "" : ", ") + n;
    }
    return s.empty() ? "none" : s;
}

int list_verb(const bus::BusConfig& config, const Options& o)
{
    const auto lib = load(config, o);
    if (!lib) {
        return 1;
    }
    for (const auto& [name, p] : *lib) {
        if (o.json) {
            std::cout << msg::to_json(p).dump() << '\n';
        } else {
            std::cout << name << " rev " << p.revision() << " primitives " << p.primitives().size() << " kind "
                      << (p.robot_kind().empty() ? "-" : p.robot_kind()) << " author "
                      << (p.author().empty() ? "-" : p.author()) << '\n';
        }
    }
    return 0;
}

int show_verb(const bus::BusConfig& config, const Options& o)
{
    const auto lib = load(config, o);
    if (!lib) {
        return 1;
    }
    const auto it = lib->find(o.name);
    if (it == lib->end()) {
        std::cerr << "pbi program show: no program '" << o.name << "' (the library has: " << names_of(*lib) << ")\n";
        return 1;
    }
    const msg::Program& p = it->second;
    if (o.json) {
        std::cout << msg::to_json(p).dump(2) << '\n';
        return 0;
    }
    std::cout << p.name() << " rev " << p.revision() << " kind " << p.robot_kind() << " author " << p.author() << '\n';
    for (std::size_t k = 0; k < p.primitives().size(); ++k) {
        std::cout << "  " << k + 1 << ". " << interpretation::describe({p.primitives()[k]}) << '\n';
    }
    return 0;
}

// Sends the command and waits for pbi-interpret's answer (and the library's change).
int change_verb(const bus::BusConfig& config, const Options& o, msg::ProgramAction action)
{
    const char* verb = action == msg::PROGRAM_DELETE ? "delete" : "rename";
    const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(o.timeout));
    bus::Participant bus(config);
    LibraryView v;
    auto lib = watch(bus, v);
    std::mutex m;
    std::condition_variable cv;
    std::optional<msg::Interpretation> answer;
    msg::ProgramCommand c;
    c.command_id("cli-" + std::to_string(::getpid()) + "-" + verb);
    const std::string id = c.command_id();
    auto answers = bus.subscriber(bus::topics::kInterpretation, [&](const msg::Interpretation& i, const bus::SampleInfo& info) {
        if (info.valid_data && i.command_id() == id) {
            std::lock_guard lock(m);
            answer = i;
            cv.notify_all();
        }
    });
    auto out = bus.publisher(bus::topics::kProgramCommand);
    // Matched with pbi-interpret's library writer too, so the change is seen here live.
    if (!out.wait_for_matched(1, timeout) || !answers.wait_for_matched(1, timeout) || !lib.wait_for_matched(1, timeout)) {
        std::cerr << "pbi program " << verb << " " << o.name << ": no pbi-interpret on " << bus::topics::kProgramCommand.name
                  << " (is it running?)\n";
        return 1;
    }
    c.stamp(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
    c.action(action);
    msg::Program target;
    target.name(o.name);
    c.target(target);
    c.new_name(o.new_name);
    c.source("cli");
    if (auto s = out.write(c); !s) {
        std::cerr << "pbi program " << verb << " " << o.name << ": " << s.error().message() << '\n';
        return 1;
    }
    std::unique_lock lock(m);
    if (!cv.wait_for(lock, timeout, [&] { return answer.has_value(); })) {
        std::cerr << "pbi program " << verb << " " << o.name << ": no answer from pbi-interpret in " << o.timeout << " s\n";
        return 1;
    }
    if (!answer->understood()) {
        std::cerr << "pbi program " << verb << " " << o.name << ": " << answer->reason() << '\n';
        return 1;
    }
    lock.unlock();
    // The library changes before the answer is sent; see the change arrive here too.
    std::unique_lock lv(v.m);
    const bool changed = v.cv.wait_for(lv, timeout, [&] {
        return action == msg::PROGRAM_DELETE ? v.disposals > 0 : v.programs.count(o.new_name) > 0;
    });
    if (!changed) {
        std::cerr << "pbi program " << verb << " " << o.name << ": answered, but the library topic did not change\n";
        return 1;
    }
    std::cout << answer->summary() << '\n';
    return 0;
}

}  // namespace

void add_program_verbs(CLI::App& pbi, bus::BusConfig& config, int& exit_code)
{
    auto o = std::make_shared<Options>();
    auto* prog = pbi.add_subcommand("program", "The program library: list, show, delete, rename");
    prog->require_subcommand(1);
    auto* list = prog->add_subcommand("list", "Every stored program: name, revision, primitives");
    auto* show = prog->add_subcommand("show", "One program's primitives");
    auto* del = prog->add_subcommand("delete", "Remove a program (through pbi-interpret)");
    auto* ren = prog->add_subcommand("rename", "Rename a program (through pbi-interpret)");
    for (auto* s : {list, show}) {
        s->add_option("--file", o->file, "read this library file instead of pbi/program/library");
        s->add_flag("--json", o->json, "JSON, as on the bus");
    }
    for (auto* s : {list, show, del, ren}) {
        s->add_option("--timeout", o->timeout, "seconds to wait for the bus (default 5)")->check(CLI::Range(0.1, 600.0));
    }
    for (auto* s : {show, del, ren}) {
        s->add_option("name", o->name, "program name")->required();
    }
    ren->add_option("new_name", o->new_name, "its new name")->required();
    list->callback([o, &config, &exit_code] { exit_code = list_verb(config, *o); });
    show->callback([o, &config, &exit_code] { exit_code = show_verb(config, *o); });
    del->callback([o, &config, &exit_code] { exit_code = change_verb(config, *o, msg::PROGRAM_DELETE); });
    ren->callback([o, &config, &exit_code] { exit_code = change_verb(config, *o, msg::PROGRAM_RENAME); });
}

}  // namespace pbi::cli
