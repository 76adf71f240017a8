// pbi-test-model-saver FILE FIRST: saves program models to FILE again and again, as
// pbi-interpret does after an execution, until killed. Save i (i = FIRST, FIRST + 1, ...)
// writes one model named "save-<i>" with i % 7 + 1 executions and prints "saved <i>"
// once save_models returned. The faults test kills it with SIGKILL at random moments and
// reads the file back.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "intention/model.hpp"
#include "intention/store.hpp"
#include <pbi_idl/parameters.hpp>

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: pbi-test-model-saver FILE FIRST\n");
        return 2;
    }
    using namespace pbi;
    std::vector<msg::PrimitiveCall> prims(2);
    prims[0].primitive("Goto");
    prims[0].parameters({msg::point_parameter("position", 1.2, 0.6)});
    prims[1].primitive("Goto");
    prims[1].parameters({msg::point_parameter("position", 0.2, -0.3)});
    intention::Execution e;
    for (int k = 0; k <= 40; ++k) {
        const double t = 0.1 * k;
        e.poses.push_back({t, 0.3 * t, 0.1 * t, 0.05 * t});
    }
    e.actions = {{0.5, 1.5}, {2.0, 3.5}};
    for (long i = std::atol(argv[2]);; ++i) {
        std::vector<intention::Execution> executions(static_cast<std::size_t>(i % 7 + 1), e);
        auto model = intention::ProgramModel::build("save-" + std::to_string(i), prims, executions);
        if (!model) {
            std::fprintf(stderr, "pbi-test-model-saver: %s\n", model.error().message().c_str());
            return 1;
        }
        auto saved = intention::save_models(argv[1], {&*model});
        if (!saved) {
            std::fprintf(stderr, "pbi-test-model-saver: %s\n", saved.error().message().c_str());
            return 1;
        }
        std::printf("saved %ld\n", i);
        std::fflush(stdout);
    }
}
