// pbi-store-saver FILE FIRST: saves programs into the library FILE in a loop, for
// store_test's crash test: save number i (from FIRST on) stores program "p<i % 7>" whose
// contents are made from i (program_for(i) in store_test.cpp), then prints "saved <i>"
// once save() has returned. It runs until killed.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <pbi_idl/parameters.hpp>

#include "store/library.hpp"

using namespace pbi;

static std::string name_of(long i)
{
    std::string n = "p";
    n += std::to_string(i % 7);
    return n;
}

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: pbi-store-saver FILE FIRST\n");
        return 2;
    }
    try {
        store::ProgramLibrary lib(argv[1]);
        for (long i = std::atol(argv[2]);; ++i) {
            msg::Program p;
            p.name(name_of(i));
            p.author("saver");
            p.robot_kind("mobile-vacuum");
            std::vector<msg::PrimitiveCall> calls;
            // 50..249 primitives: a file of tens of kB, so a kill often lands mid-write.
            const long n = 50 + (i * 37) % 200;
            for (long k = 0; k < n; ++k) {
                calls.push_back(msg::primitive_call("Goto", {msg::point_parameter("position", double(i), double(k))}));
            }
            p.primitives(calls);
            if (auto saved = lib.save(p, i); !saved) {
                std::fprintf(stderr, "pbi-store-saver: %s\n", saved.error().message().c_str());
                return 1;
            }
            std::printf("saved %ld\n", i);
            std::fflush(stdout);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pbi-store-saver: %s\n", e.what());
        return 1;
    }
}
