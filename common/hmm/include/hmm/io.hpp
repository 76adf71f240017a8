// Files: model sets and MLLR transforms (protobuf in a checked envelope), and a user's own
// data as text.
//
// Model and transform files: 8-byte magic ("PBIHMMS\n" models, "PBIHMMX\n" transforms),
// format version (uint32, little endian), payload length (uint64), CRC-32 of the payload,
// then the protobuf payload. A file that is truncated, corrupt, of a newer version, or whose
// contents fail validation is refused as a whole with one line naming the file and the
// problem; nothing is half-loaded. Saving replaces the file atomically (base::replace_file).
//
// Data: a frame file has one frame per line, whitespace-separated numbers; blank lines and
// lines starting with '#' are ignored; every frame must have as many values as the first.
// A manifest has one sentence per line: a frame file (relative to the data folder) followed
// by its labels, e.g. "user1/s0001.txt PTI WVF GBG".
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "base/file_system.hpp"
#include "hmm/mllr.hpp"
#include "hmm/model.hpp"
#include "hmm/status.hpp"
#include "hmm/train.hpp"

namespace pbi::hmm {

inline constexpr unsigned kModelFormatVersion = 1;

std::string serialize_models(const ModelSet& models);
// `name` is used in messages (usually the path).
Expected<ModelSet> parse_models(const std::string& bytes, const std::string& name);
// Replaced atomically (base::replace_file); `fs` is for tests that make the disk fail.
Status save_models(const ModelSet& models, const std::string& path, base::FileSystem& fs = base::posix_file_system());
Expected<ModelSet> load_models(const std::string& path);

std::string serialize_transform(const MllrTransform& t);
Expected<MllrTransform> parse_transform(const std::string& bytes, const std::string& name);
Status save_transform(const MllrTransform& t, const std::string& path);
Expected<MllrTransform> load_transform(const std::string& path);

// D x T frames. Errors: "path:line: field k 'x' is not a number", "... is nan", "... has 43
// values, line 1 has 44".
Expected<Eigen::MatrixXd> read_frames(const std::string& path);
Status write_frames(const Eigen::MatrixXd& frames, const std::string& path);

struct ManifestEntry {
  std::string file;
  std::vector<std::string> labels;
  int line = 0;
};
Expected<std::vector<ManifestEntry>> read_manifest(const std::string& path);
// Every sentence of the manifest, frames read from `data_dir`/file; the first bad file
// stops the load with its error.
Expected<std::vector<Sentence>> load_corpus(const std::string& data_dir, const std::string& manifest);

}  // namespace pbi::hmm
