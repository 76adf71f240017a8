#include "hmm/score.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

namespace pbi::hmm {

void Scorer::add(const std::vector<std::string>& reference, const std::vector<std::string>& hypothesis) {
  pairs_.push_back(Pair{reference, hypothesis});
}

namespace {
constexpr int kSub = 10, kDel = 7, kIns = 7;
enum Op { kHit, kSubst, kDelete, kInsert };
}  // namespace

ScoreResult Scorer::result() const {
  ScoreResult r;
  std::set<std::string> all;
  for (const Pair& p : pairs_) {
    all.insert(p.ref.begin(), p.ref.end());
    all.insert(p.hyp.begin(), p.hyp.end());
  }
  r.labels.assign(all.begin(), all.end());
  std::map<std::string, int> idx;
  for (size_t i = 0; i < r.labels.size(); ++i) idx[r.labels[i]] = static_cast<int>(i);
  const int l = static_cast<int>(r.labels.size());
  r.confusion = Eigen::MatrixXi::Zero(l + 1, l + 1);
  for (const Pair& p : pairs_) {
    const int n = static_cast<int>(p.ref.size()), m = static_cast<int>(p.hyp.size());
    std::vector<std::vector<int>> cost(n + 1, std::vector<int>(m + 1, 0));
    std::vector<std::vector<Op>> op(n + 1, std::vector<Op>(m + 1, kHit));
    for (int i = 1; i <= n; ++i) {
      cost[i][0] = i * kDel;
      op[i][0] = kDelete;
    }
    for (int j = 1; j <= m; ++j) {
      cost[0][j] = j * kIns;
      op[0][j] = kInsert;
    }
    for (int i = 1; i <= n; ++i) {
      for (int j = 1; j <= m; ++j) {
        const bool same = p.ref[i - 1] == p.hyp[j - 1];
        int best = cost[i - 1][j - 1] + (same ? 0 : kSub);
        Op o = same ? kHit : kSubst;
        if (cost[i - 1][j] + kDel < best) {
          best = cost[i - 1][j] + kDel;
          o = kDelete;
        }
        if (cost[i][j - 1] + kIns < best) {
          best = cost[i][j - 1] + kIns;
          o = kInsert;
        }
        cost[i][j] = best;
        op[i][j] = o;
      }
    }
    int i = n, j = m;
    bool perfect = true;
    while (i > 0 || j > 0) {
      switch (op[i][j]) {
        case kHit:
          ++r.hits;
          ++r.confusion(idx[p.ref[i - 1]], idx[p.hyp[j - 1]]);
          --i;
          --j;
          break;
        case kSubst:
          ++r.substitutions;
          ++r.confusion(idx[p.ref[i - 1]], idx[p.hyp[j - 1]]);
          perfect = false;
          --i;
          --j;
          break;
        case kDelete:
          ++r.deletions;
          ++r.confusion(idx[p.ref[i - 1]], l);
          perfect = false;
          --i;
          break;
        case kInsert:
          ++r.insertions;
          ++r.confusion(l, idx[p.hyp[j - 1]]);
          perfect = false;
          --j;
          break;
      }
    }
    r.n += n;
    ++r.sentences;
    r.sentences_correct += perfect;
  }
  return r;
}

std::string ScoreResult::report() const {
  std::ostringstream os;
  char buf[256];
  os << "====================== Results Analysis =======================\n";
  std::snprintf(buf, sizeof buf, "SENT: %%Correct=%.2f [H=%d, S=%d, N=%d]\n", percent_sentences(),
                sentences_correct, sentences - sentences_correct, sentences);
  os << buf;
  std::snprintf(buf, sizeof buf, "WORD: %%Corr=%.2f, Acc=%.2f [H=%d, D=%d, S=%d, I=%d, N=%d]\n",
                percent_correct(), percent_accuracy(), hits, deletions, substitutions, insertions, n);
  os << buf;
  os << "------------------------ Confusion Matrix -------------------------\n";
  size_t w = 4;
  for (const auto& s : labels) w = std::max(w, s.size());
  auto cell = [&](const std::string& s) {
    os << std::string(w + 1 - std::min(w, s.size()), ' ') << s;
  };
  cell("");
  for (const auto& s : labels) cell(s);
  cell("Del");
  os << '\n';
  const int l = static_cast<int>(labels.size());
  for (int i = 0; i <= l; ++i) {
    cell(i < l ? labels[i] : "Ins");
    for (int j = 0; j <= l; ++j) cell(i == l && j == l ? "" : std::to_string(confusion(i, j)));
    os << '\n';
  }
  os << "===================================================================\n";
  return os.str();
}

}  // namespace pbi::hmm
