#include "harness.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <spdlog/spdlog.h>

namespace pbi::fuzz {

std::vector<Harness>& registry() {
    static std::vector<Harness> r;
    return r;
}

std::string scratch_file(const char* harness, const std::uint8_t* data, std::size_t size) {
    const char* tmp = std::getenv("TMPDIR");
    const std::string path = std::string(tmp != nullptr && *tmp != 0 ? tmp : "/tmp") + "/pbi-fuzz-" + harness + "-" +
                             std::to_string(::getpid());
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path;
}

int initialize(const char* name, SeedsFn seeds) {
    spdlog::set_level(spdlog::level::off);
    const char* dir = std::getenv("PBI_FUZZ_WRITE_SEEDS");
    if (dir == nullptr || *dir == 0) {
        return 0;
    }
    std::filesystem::create_directories(dir);
    int n = 0;
    for (const auto& s : seeds()) {
        std::ofstream out(std::string(dir) + "/" + name + "-seed-" + std::to_string(n++), std::ios::binary);
        out << s;
    }
    std::printf("%s: %d seeds written to %s\n", name, n, dir);
    std::exit(0);
}

}  // namespace pbi::fuzz

namespace pbi::fuzz {

std::string repo_file(const std::string& relative) {
    std::ifstream in(std::string(PBI_SOURCE_DIR) + "/" + relative, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace pbi::fuzz
