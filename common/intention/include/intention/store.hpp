// Program models on disk (protobuf, common/intention/proto/intention.proto): the arc
// statistics and counts of every model, so that pbi-interpret keeps what it learnt across
// restarts. The densities are remade from the statistics on load. Writes are atomic
// (base::replace_file): on any failure the old file stays.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "base/file_system.hpp"
#include "intention/model.hpp"

namespace pbi::intention {

inline constexpr uint32_t kModelFileVersion = 1;

// Errors name the file and what failed (create, write, fsync, rename). `fs` is for tests
// that make the disk fail.
Expected<bool> save_models(const std::string& path, const std::vector<const ProgramModel*>& models,
                           base::FileSystem& fs = base::posix_file_system());
// The same with what people answered to each program's offers (Monitor::answers).
Expected<bool> save_models(const std::string& path, const std::vector<const ProgramModel*>& models,
                           const std::map<std::string, Answers>& answers, base::FileSystem& fs = base::posix_file_system());

// Errors name the file and, for a bad entry, the program, state and field with its value:
// missing file, not a model file, a newer version, a primitive that is not valid JSON, a
// state count that does not match the primitives, non-finite or negative statistics.
Expected<std::vector<ProgramModel>> load_models(const std::string& path);
// The answers kept with the models (none in a file written before they were). Errors as
// load_models's, and a non-finite offset naming its program.
Expected<std::map<std::string, Answers>> load_answers(const std::string& path);

}  // namespace pbi::intention
