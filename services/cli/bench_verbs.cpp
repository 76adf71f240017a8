#include "bench_verbs.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

extern char** environ;

namespace pbi::cli {

namespace {

namespace fs = std::filesystem;
constexpr std::string_view kPrefix = "pbi-bench-";

std::vector<fs::path> benchmarks()
{
    const fs::path dir = fs::read_symlink("/proc/self/exe").parent_path();
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(kPrefix, 0) == 0 && entry.is_regular_file() && access(entry.path().c_str(), X_OK) == 0) {
            found.push_back(entry.path());
        }
    }
    std::sort(found.begin(), found.end());
    return found;
}

// Runs one benchmark, passing its output through; appends its BENCH lines to `figures`.
int run(const fs::path& exe, const std::vector<std::string>& args, std::vector<std::string>& figures)
{
    int out[2];
    if (pipe(out) != 0) {
        return 1;
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, out[0]);
    std::vector<std::string> argv{exe.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (auto& a : argv) {
        cargv.push_back(a.data());
    }
    cargv.push_back(nullptr);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, cargv[0], &actions, nullptr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(out[1]);
    if (rc != 0) {
        close(out[0]);
        std::fprintf(stderr, "pbi bench: cannot start %s: %s\n", exe.c_str(), std::strerror(rc));
        return 1;
    }
    FILE* in = fdopen(out[0], "r");
    char* line = nullptr;
    size_t cap = 0;
    while (getline(&line, &cap, in) > 0) {
        std::fputs(line, stdout);
        std::fflush(stdout);
        if (std::strncmp(line, "BENCH ", 6) == 0) {
            std::string l(line);
            figures.push_back(l.substr(0, l.find_last_not_of("\r\n") + 1));
        }
    }
    std::free(line);
    std::fclose(in);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

void add_bench_verbs(CLI::App& pbi, int& exit_code)
{
    struct Options {
        std::string name;
        std::vector<std::string> args;
        bool list = false;
        bool quick = false;
    };
    auto o = std::make_shared<Options>();
    auto* bench = pbi.add_subcommand("bench", "Run the benchmarks of this build and print their BENCH lines");
    bench->add_option("NAME", o->name, "One benchmark, e.g. latency (pbi-bench-latency); all when left out");
    bench->add_flag("--list", o->list, "List the benchmarks instead of running them");
    bench->add_flag("--quick", o->quick, "Short runs: every benchmark takes --quick");
    bench->add_option("ARGS", o->args, "More arguments for the benchmark, after NAME and --, e.g. latency -- --seconds 10");
    bench->callback([o, &exit_code] {
        std::vector<fs::path> chosen;
        for (const auto& b : benchmarks()) {
            const std::string short_name = b.filename().string().substr(kPrefix.size());
            if (o->list) {
                std::cout << short_name << '\n';
            } else if (o->name.empty() || o->name == short_name || o->name == b.filename().string()) {
                chosen.push_back(b);
            }
        }
        if (o->list) {
            exit_code = 0;
            return;
        }
        if (chosen.empty()) {
            std::cerr << "pbi bench: no benchmark named '" << o->name << "' next to this pbi (see pbi bench --list)\n";
            exit_code = 2;
            return;
        }
        if (o->quick) {
            o->args.insert(o->args.begin(), "--quick");
        }
        std::vector<std::string> figures;
        int failed = 0;
        for (const auto& b : chosen) {
            std::cout << "== " << b.filename().string() << '\n' << std::flush;
            if (const int rc = run(b, o->args, figures); rc != 0) {
                std::cerr << "pbi bench: " << b.filename().string() << " exited with " << rc << '\n';
                ++failed;
            }
        }
        std::cout << "== figures\n";
        for (const auto& f : figures) {
            std::cout << f << '\n';
        }
        exit_code = failed == 0 ? 0 : 1;
    });
}

}  // namespace pbi::cli
