// pbi-gesture's tools, one function per subcommand. Each reports its progress on stderr
// and returns the exit code: 0, or 1 with one line "pbi-gesture <verb>: <why>".
#pragma once

#include <string>
#include <vector>

#include "gesture/training.hpp"
#include "hmm/train.hpp"

namespace pbi::gesture_service {

// `pbi-gesture train`: models from simulated training users (thesis 4.2.3) into `out`.
int train(const std::string& out, const gesture::CorpusOptions& corpus, int threads);
// `pbi-gesture corpus`: the sentences of user_sentences() as a folder for `pbi model
// train` / `pbi model adapt` (manifest.txt, dict.txt, one frame file per sentence).
int write_corpus(const std::string& dir, int user_seed, int sentences, const gesture::CorpusOptions& corpus);
// `pbi-gesture adapt`: a new simulated user's diagonal MLLR transform (gesture/adapt.hpp) of
// the models in `models`, from `sentences` of that user, into `out`.
int adapt(const std::string& models, int user_seed, int sentences, const std::string& out);

// Sentences of one simulated user (user_seed >= 0) or of the training users of `corpus`.
std::vector<hmm::Sentence> user_sentences(int user_seed, int sentences, const gesture::CorpusOptions& corpus);

}  // namespace pbi::gesture_service
