#include "speech/recognizer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string_view>

#include <pocketsphinx.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fsg_model.h>
#include <sphinxbase/jsgf.h>
#include <sphinxbase/logmath.h>

namespace pbi::speech {
namespace {

// sphinxbase logs through one global FILE*. We keep it silent, and while configuring we
// point it at a temporary file so that its ERROR lines can go into our one-line messages.
std::mutex g_log_mutex;

class LogCapture {
public:
    LogCapture() : lock_(g_log_mutex), file_(std::tmpfile()) { err_set_logfp(file_); }
    ~LogCapture()
    {
        err_set_logfp(nullptr);
        if (file_ != nullptr) {
            std::fclose(file_);
        }
    }
    LogCapture(const LogCapture&) = delete;
    LogCapture& operator=(const LogCapture&) = delete;

    // The ERROR/FATAL lines logged so far, joined with "; ".
    std::string errors()
    {
        if (file_ == nullptr) {
            return {};
        }
        std::fflush(file_);
        std::rewind(file_);
        std::string out;
        char line[1024];
        while (std::fgets(line, sizeof line, file_) != nullptr) {
            std::string s(line);
            while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) {
                s.pop_back();
            }
            if (s.rfind("ERROR", 0) == 0 || s.rfind("FATAL", 0) == 0) {
                out += (out.empty() ? "" : "; ") + s;
            }
        }
        std::fseek(file_, 0, SEEK_END);
        return out;
    }

private:
    std::lock_guard<std::mutex> lock_;
    FILE* file_;
};

std::string rule_short_name(const char* full)
{
    std::string s(full);
    if (!s.empty() && s.front() == '<') {
        s.erase(0, 1);
    }
    if (!s.empty() && s.back() == '>') {
        s.pop_back();
    }
    if (auto dot = s.rfind('.'); dot != std::string::npos) {
        s.erase(0, dot + 1);
    }
    return s;
}

void require_file(const std::string& what, const std::string& path)
{
    if (path.empty()) {
        throw SpeechError(what + ": no path configured");
    }
    if (!std::filesystem::exists(path)) {
        throw SpeechError(what + " '" + path + "' does not exist (Debian: apt-get install pocketsphinx-en-us)");
    }
}

struct DecoderDeleter {
    void operator()(ps_decoder_t* ps) const { ps_free(ps); }
};
using DecoderPtr = std::unique_ptr<ps_decoder_t, DecoderDeleter>;

struct FsgDeleter {
    void operator()(fsg_model_t* f) const { fsg_model_free(f); }
};
using FsgPtr = std::unique_ptr<fsg_model_t, FsgDeleter>;

struct JsgfDeleter {
    void operator()(jsgf_t* g) const { jsgf_grammar_free(g); }
};

// A word acceptor made from an FSG: arcs listed once so that parse() needs no sphinxbase.
struct Acceptor {
    std::string rule;
    int start = 0;
    int final = 0;
    std::vector<std::string> vocab;                    // word id -> text
    std::vector<std::vector<std::pair<int, int>>> arcs;  // state -> (word id or -1, to)

    bool accepts(const std::vector<std::string>& words) const { return states_after(words).count(final) > 0; }

    // The states reachable after `words` (closed under null arcs); empty if none.
    std::set<int> states_after(const std::vector<std::string>& words) const
    {
        std::set<int> states{start};
        close(states);
        for (const auto& w : words) {
            auto it = std::find(vocab.begin(), vocab.end(), w);
            if (it == vocab.end()) {
                return {};
            }
            const int wid = static_cast<int>(it - vocab.begin());
            std::set<int> next;
            for (int s : states) {
                for (auto [arc_wid, to] : arcs[static_cast<size_t>(s)]) {
                    if (arc_wid == wid) {
                        next.insert(to);
                    }
                }
            }
            close(next);
            if (next.empty()) {
                return {};
            }
            states = std::move(next);
        }
        return states;
    }

    // Whether any word arc leaves one of `states`.
    bool can_continue(const std::set<int>& states) const
    {
        for (int s : states) {
            for (auto [wid, to] : arcs[static_cast<size_t>(s)]) {
                if (wid >= 0) {
                    return true;
                }
            }
        }
        return false;
    }

    void close(std::set<int>& states) const
    {
        std::vector<int> todo(states.begin(), states.end());
        while (!todo.empty()) {
            const int s = todo.back();
            todo.pop_back();
            for (auto [wid, to] : arcs[static_cast<size_t>(s)]) {
                if (wid < 0 && states.insert(to).second) {
                    todo.push_back(to);
                }
            }
        }
    }
};

Acceptor make_acceptor(const std::string& rule, fsg_model_t* fsg)
{
    Acceptor a;
    a.rule = rule;
    a.start = fsg_model_start_state(fsg);
    a.final = fsg_model_final_state(fsg);
    const int n = fsg_model_n_state(fsg);
    for (int w = 0; w < fsg_model_n_word(fsg); ++w) {
        a.vocab.emplace_back(fsg_model_word_str(fsg, w));
    }
    a.arcs.resize(static_cast<size_t>(n));
    // The arcs leaving each state, word arcs and null arcs (wid -1) alike: linear in arcs,
    // where asking fsg_model_trans for every pair of states is quadratic in states.
    for (int i = 0; i < n; ++i) {
        for (fsg_arciter_t* it = fsg_model_arcs(fsg, i); it != nullptr; it = fsg_arciter_next(it)) {
            const fsg_link_t* link = fsg_arciter_get(it);
            a.arcs[static_cast<size_t>(i)].emplace_back(std::max(-1, fsg_link_wid(link)), fsg_link_to_state(link));
        }
    }
    return a;
}

// Reads "word PH ON ES" lines; returns (word, phones) with file:line errors.
std::vector<std::pair<std::string, std::string>> read_extra_dictionary(const std::string& path)
{
    std::ifstream in(path);
    if (!in) {
        throw SpeechError(path + ": cannot read the extra dictionary");
    }
    std::vector<std::pair<std::string, std::string>> out;
    std::string line;
    for (int lineno = 1; std::getline(in, line); ++lineno) {
        if (auto c = line.find_first_of(";#"); c != std::string::npos) {
            line.erase(c);
        }
        std::istringstream ss(line);
        std::string word, phone, phones;
        if (!(ss >> word)) {
            continue;
        }
        while (ss >> phone) {
            phones += (phones.empty() ? "" : " ") + phone;
        }
        if (phones.empty()) {
            throw SpeechError(path + ":" + std::to_string(lineno) + ": word '" + word +
                              "' has no phones (expected 'word PH ON ES')");
        }
        out.emplace_back(word, phones);
    }
    return out;
}

}  // namespace

struct Recognizer::Impl {
    DecoderPtr grammar;
    DecoderPtr phones;
    DecoderPtr keyword;  // keyphrase search; null when config.keyphrase is ""
    std::vector<std::string> rules;
    std::vector<std::string> vocabulary;
    std::vector<Acceptor> acceptors;  // public rules other than the top rule, file order
    Acceptor top;                     // top_rule itself
    bool in_utterance = false;
    int64_t samples = 0;
    // Live cepstral mean normalisation starts from the model's prior means, which fit
    // neither a new microphone nor synthesized speech; the first utterance is therefore
    // decoded twice, the second time with the means it taught.
    bool cmn_adapted = false;
    std::vector<int16_t> audio;  // the current utterance, while !cmn_adapted
    std::vector<double> energies;  // dB per 10 ms frame of the current utterance
    std::vector<int16_t> frame_rest;  // < one frame, not yet in energies
    std::vector<ps_decoder_t*> decoders;  // grammar, phones and keyword if any: fed the same audio (set at construction)
};

namespace {

// The keyphrase search's own threshold: every score above it is reported (a detection
// keeps the best score of its frames), and the configured threshold decides.
constexpr const char* kKeyphraseReportFloor = "1e-100";

enum class Search { kGrammar, kPhoneLoop, kKeyphrase };

DecoderPtr make_decoder(const RecognizerConfig& c, Search search, LogCapture& log,
                        const std::vector<std::pair<std::string, std::string>>& extra_words = {})
{
    std::vector<std::string> args = {"-hmm", c.model, "-dict", c.dictionary, "-remove_silence", "no"};
    if (c.topn != 0) {
        args.insert(args.end(), {"-topn", std::to_string(c.topn)});
    }
    if (search == Search::kKeyphrase) {
        // -kws_delay 1: fed in pieces, the search reports a detection only this many frames
        // after it, and ps_end_utt does not flush it: at its default 10 a stop closed 0.1 s
        // after the word (early_hangover_s) was never reported. Overlapping detections
        // keep the best score, so reporting at once loses nothing.
        args.insert(args.end(), {"-kws_threshold", kKeyphraseReportFloor, "-kws_delay", "1"});
    } else if (search == Search::kPhoneLoop) {
        char beam[32];
        std::snprintf(beam, sizeof beam, "%g", c.phone_beam);
        args.insert(args.end(), {"-allphone", c.phone_lm, "-backtrace", "no", "-beam", beam, "-pbeam", beam});
        if (c.phone_insertion_penalty != 0) {
            char pip[32];
            std::snprintf(pip, sizeof pip, "%g", c.phone_insertion_penalty);
            args.insert(args.end(), {"-pip", pip});
        }
    } else if (c.grammar_lw != 0) {
        char lw[32];
        std::snprintf(lw, sizeof lw, "%g", c.grammar_lw);
        args.insert(args.end(), {"-lw", lw});
    }
    std::vector<char*> argv;
    for (auto& a : args) {
        argv.push_back(a.data());
    }
    cmd_ln_t* cfg = cmd_ln_parse_r(nullptr, ps_args(), static_cast<int32>(argv.size()), argv.data(), FALSE);
    if (cfg == nullptr) {
        throw SpeechError("pocketsphinx rejected its arguments: " + log.errors());
    }
    ps_decoder_t* ps = ps_init(cfg);
    cmd_ln_free_r(cfg);
    if (ps == nullptr) {
        throw SpeechError("pocketsphinx could not load model '" + c.model + "' / dictionary '" + c.dictionary +
                          "': " + log.errors());
    }
    DecoderPtr out(ps);
    if (search == Search::kKeyphrase) {
        // The search reads its phrase's pronunciations when it is set: the extra words first.
        for (const auto& [word, phones] : extra_words) {
            ps_add_word(ps, word.c_str(), phones.c_str(), FALSE);
        }
        if (ps_set_keyphrase(ps, "keyphrase", c.keyphrase.c_str()) < 0 || ps_set_search(ps, "keyphrase") < 0) {
            throw SpeechError("keyphrase '" + c.keyphrase + "': pocketsphinx refused it: " + log.errors());
        }
    }
    return out;
}

// The grammar part of construction (Recognizer and check_grammar): sphinxbase's JSGF parse
// of `path`, every public rule compiled to an FSG (listed in file order), the vocabulary of
// `top_rule` checked word by word with `in_dictionary`. Throws SpeechError naming the file.
struct LoadedGrammar {
    std::vector<std::string> rules;       // public rules, file order
    std::vector<std::string> vocabulary;  // words of top_rule, sorted
    std::vector<Acceptor> acceptors;      // public rules other than top_rule, file order
    Acceptor top_acceptor;
    FsgPtr top;
};

// jsgf_build_fsg copies a rule's expansion at every reference to it, and X+ twice (X | X
// <X+>): nested repetitions or rules referring twice to the one before take exponential
// time and memory (fuzz finding: 37 nested `+` ran for minutes, then out of memory). This
// estimates the arcs each public rule expands to, from the text without comments, and
// refuses more than kMaxArcs: the deployed <command> has a few hundred, and at 10,000 the
// build (and make_acceptor, quadratic in states) already takes about a second.
constexpr double kMaxArcs = 10000;
constexpr int kMaxRepetitions = 64;  // * and + in all (the deployed grammars have none)

void check_expansion(const std::string& path, const std::string& code, const std::vector<std::size_t>& lines)
{
    // Tokens: one of ;=|()[]*+/ , a <rule name>, or a word; control characters (a NUL
    // too) separate them.
    const auto blank = [](char x) { return static_cast<unsigned char>(x) <= ' ' || x == 0x7f; };
    std::vector<std::string> tokens;
    std::vector<std::size_t> token_lines;
    for (std::size_t i = 0; i < code.size();) {
        const char c = code[i];
        if (!blank(c)) token_lines.push_back(lines[i]);
        if (blank(c)) {
            ++i;
        } else if (std::string_view(";=|()[]*+/").find(c) != std::string_view::npos) {
            tokens.emplace_back(1, c);
            ++i;
        } else if (c == '<') {
            // A rule name runs to its '>' without a blank or another '<'; else the '<' is a
            // token of its own (fuzz finding: "<" before a line's "<a4> =" hid rule a4's
            // definition, and the references to it were counted as one arc each).
            std::size_t end = i + 1;
            while (end < code.size() && code[end] != '>' && code[end] != '<' && !blank(code[end])) ++end;
            const std::size_t stop = end < code.size() && code[end] == '>' ? end + 1 : i + 1;
            tokens.push_back(code.substr(i, stop - i));
            i = stop;
        } else {
            std::size_t j = i;
            while (j < code.size() && !blank(code[j]) &&
                   std::string_view(";=|()[]*+/<").find(code[j]) == std::string_view::npos) {
                ++j;
            }
            tokens.push_back(code.substr(i, j - i));
            i = j;
        }
    }
    // Statements: "grammar NAME", "[public] <name> = body". Read generously, so as not to
    // underestimate: a rule is defined by the first "<name> =" of a statement, whatever
    // precedes it, and public when "public" does; every rule counts as public.
    std::string grammar;
    std::map<std::string, std::pair<std::size_t, std::size_t>> bodies;  // rule -> token range
    for (std::size_t i = 0; i < tokens.size();) {
        std::size_t end = i;
        while (end < tokens.size() && tokens[end] != ";") ++end;
        for (std::size_t k = i; k < end; ++k) {
            if (tokens[k] == "grammar" && k + 1 < end && tokens[k + 1] != "=") {
                grammar = tokens[k + 1];
                break;
            }
            if (k + 1 < end && tokens[k].size() > 2 && tokens[k].front() == '<' && tokens[k + 1] == "=") {
                // sphinxbase keeps the first of two definitions without a word, and the
                // estimate would read the other (fuzz finding: a doubling chain whose
                // <a15> was defined twice, the second time as two undefined rules).
                const auto [it, first] = bodies.try_emplace(tokens[k].substr(1, tokens[k].size() - 2), k + 2, end);
                if (!first) {
                    throw SpeechError(path + ":" + std::to_string(token_lines[k]) + ": rule " + tokens[k] +
                                      " is defined a second time (first on line " +
                                      std::to_string(token_lines[it->second.first - 2]) + ")");
                }
                break;
            }
        }
        i = end + 1;
    }
    std::map<std::string, double> sizes;
    std::set<std::string> open;
    int repetitions = 0;
    std::function<double(const std::string&)> rule_size;
    // alts := seq ('|' seq)*; seq := item*; item := primary ('*' | '+')*;
    // primary := word | <ref> | '(' alts ')' | '[' alts ']' | '/' weight '/'.
    auto body_size = [&](std::size_t from, std::size_t to) {
        std::size_t at = from;
        std::function<double()> alts;
        auto primary = [&]() -> double {
            const std::string& t = tokens[at++];
            if (t == "(" || t == "[") {
                const double inner = alts();
                if (at < to && (tokens[at] == ")" || tokens[at] == "]")) ++at;
                return inner + (t == "[" ? 1 : 0);
            }
            if (t == "/") {
                while (at < to && tokens[at] != "/") ++at;
                if (at < to) ++at;
                return 0;
            }
            if (t.size() > 2 && t.front() == '<' && t != "<NULL>") {
                std::string ref = t.substr(1, t.size() - 2);
                if (const auto dot = ref.rfind('.'); dot != std::string::npos) {
                    ref = ref.substr(0, dot) == grammar ? ref.substr(dot + 1) : std::string();
                }
                return std::max(1.0, rule_size(ref));
            }
            return 1;
        };
        auto seq = [&]() {
            double total = 0;
            while (at < to && tokens[at] != "|" && tokens[at] != ")" && tokens[at] != "]") {
                double item = primary();
                for (int ops = 0; at < to && (tokens[at] == "*" || tokens[at] == "+"); ++ops) {
                    // Each operator is a rule of sphinxbase's around the item, and null arcs
                    // to close over: X** means X* and took seconds 90 deep (fuzz finding).
                    if (ops > 0 || ++repetitions > kMaxRepetitions) {
                        throw SpeechError(path + ": " + (ops > 0 ? "a repeated repetition (X** or X+*)" :
                                                         "more than " + std::to_string(kMaxRepetitions) +
                                                             " repetitions (* and +)"));
                    }
                    item = tokens[at++] == "+" ? 2 * item + 1 : item + 2;
                }
                total = std::min(total + item, 1e300);
            }
            return total;
        };
        alts = [&]() {
            double total = seq();
            while (at < to && tokens[at] == "|") {
                ++at;
                total = std::min(total + seq(), 1e300);
            }
            return total;
        };
        double total = 0;
        while (at < to) {
            total = std::min(total + alts(), 1e300);
            if (at < to) ++at;  // an unmatched ) or ]
        }
        return total;
    };
    rule_size = [&](const std::string& name) -> double {
        if (auto it = sizes.find(name); it != sizes.end()) return it->second;
        const auto body = bodies.find(name);
        if (body == bodies.end() || !open.insert(name).second) return 1;  // unknown, or recursion: one arc
        const double n = body_size(body->second.first, body->second.second);
        open.erase(name);
        return sizes[name] = n;
    };
    for (const auto& [name, body] : bodies) {
        if (const double n = rule_size(name); n > kMaxArcs) {
            char count[32];
            std::snprintf(count, sizeof count, "%.3g", n);
            throw SpeechError(path + ": rule <" + name + "> expands to about " + count + " arcs, more than " +
                              std::to_string(static_cast<long>(kMaxArcs)) +
                              " (nested repetitions, or rules referring many times to each other)");
        }
    }
}

// What sphinxbase 0.8's JSGF code mishandles, refused before it runs (grammar fuzz harness
// findings, tests/fuzz/regressions/grammar): an `import` (it searches the grammar's
// directory for other files, and leaks when one is missing) and <VOID> (its expansion
// returns without popping sphinxbase's rule stack, as a failed build does, see below).
// Scans the text without comments, quoted tokens and {tags}.
void precheck_jsgf(const std::string& path, const std::string& text)
{
    std::string code;
    std::size_t line = 1, i = 0;
    std::vector<std::size_t> lines;  // line of each character of `code`
    auto keep = [&](char c) {
        code += c;
        lines.push_back(line);
    };
    while (i < text.size()) {
        const char c = text[i];
        if (c == '\n') {
            keep(' ');
            ++line;
            ++i;
        } else if (text.compare(i, 2, "//") == 0) {
            i = text.find('\n', i);
            i = i == std::string::npos ? text.size() : i;
        } else if (text.compare(i, 2, "/*") == 0) {
            const std::size_t end = text.find("*/", i + 2);
            const std::size_t stop = end == std::string::npos ? text.size() : end + 2;
            line += static_cast<std::size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(i),
                                                        text.begin() + static_cast<std::ptrdiff_t>(stop), '\n'));
            i = stop;
            keep(' ');
        } else if (c == '"' || c == '{') {
            const char close = c == '"' ? '"' : '}';
            std::size_t j = i + 1;
            while (j < text.size() && text[j] != close) {
                j += text[j] == '\\' ? 2 : 1;
            }
            const std::size_t stop = std::min(text.size(), j + 1);
            line += static_cast<std::size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(i),
                                                        text.begin() + static_cast<std::ptrdiff_t>(stop), '\n'));
            i = stop;
            keep(c == '"' ? 'q' : ' ');  // a quoted token is one word; a tag is none
        } else {
            keep(c);
            ++i;
        }
    }
    auto word_at = [&](std::size_t at, const std::string& w) {
        const auto ident = [](char x) { return std::isalnum(static_cast<unsigned char>(x)) || x == '_'; };
        return code.compare(at, w.size(), w) == 0 && (at == 0 || !ident(code[at - 1])) &&
               (at + w.size() >= code.size() || !ident(code[at + w.size()]));
    };
    for (std::size_t at = 0; at < code.size(); ++at) {
        if (word_at(at, "import")) {
            throw SpeechError(path + ":" + std::to_string(lines[at]) +
                              ": 'import' is not supported (a PBI grammar is one self-contained file)");
        }
        if (code.compare(at, 6, "<VOID>") == 0) {
            throw SpeechError(path + ":" + std::to_string(lines[at]) +
                              ": <VOID> is not supported (sphinxbase 0.8 mishandles it)");
        }
    }
    check_expansion(path, code, lines);
}

LoadedGrammar load_grammar(const std::string& path, const std::string& top_rule, logmath_t* lmath, float lw,
                           LogCapture& log, const std::function<bool(const std::string&)>& in_dictionary)
{
    LoadedGrammar out;
    std::string text;
    {
        std::ifstream in(path, std::ios::binary);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    precheck_jsgf(path, text);
    std::unique_ptr<jsgf_t, JsgfDeleter> jsgf(jsgf_parse_file(path.c_str(), nullptr));
    if (!jsgf) {
        const std::string why = log.errors();
        throw SpeechError(path + ": not a valid JSGF grammar" + (why.empty() ? "" : ": " + why));
    }
    std::vector<jsgf_rule_t*> public_rules;  // the iteration runs to its end, which frees the iterator
    for (jsgf_rule_iter_t* it = jsgf_rule_iter(jsgf.get()); it != nullptr; it = jsgf_rule_iter_next(it)) {
        if (jsgf_rule_public(jsgf_rule_iter_rule(it))) {
            public_rules.push_back(jsgf_rule_iter_rule(it));
        }
    }
    for (jsgf_rule_t* rule : public_rules) {
        const std::string name = rule_short_name(jsgf_rule_name(rule));
        out.rules.push_back(name);
        // jsgf_build_fsg returns an FSG even when it failed (an undefined rule, left
        // recursion): it logs an ERROR, and its rule stack is then corrupt, so that the
        // next build would crash (fuzz finding). Its errors are the test.
        const std::size_t errors_before = log.errors().size();
        FsgPtr fsg(jsgf_build_fsg(jsgf.get(), rule, lmath, lw));
        if (const std::string errors = log.errors(); !fsg || errors.size() != errors_before) {
            throw SpeechError(path + ": rule <" + name + "> cannot be compiled: " +
                              errors.substr(std::min(errors_before, errors.size())));
        }
        if (name == top_rule) {
            out.top_acceptor = make_acceptor(name, fsg.get());
            out.top = std::move(fsg);
        } else {
            out.acceptors.push_back(make_acceptor(name, fsg.get()));
        }
    }
    if (!out.top) {
        throw SpeechError(path + ": no public rule <" + top_rule + "> (top_rule)");
    }
    // jsgf_rule_iter returns rules in hash order; put them back in file order.
    {
        auto pos = [&](const std::string& r) { return text.find("public <" + r + ">"); };
        std::sort(out.rules.begin(), out.rules.end(),
                  [&](const std::string& a, const std::string& b) { return pos(a) < pos(b); });
        std::sort(out.acceptors.begin(), out.acceptors.end(),
                  [&](const Acceptor& a, const Acceptor& b) { return pos(a.rule) < pos(b.rule); });
    }

    std::vector<std::string> missing;
    for (int w = 0; w < fsg_model_n_word(out.top.get()); ++w) {
        const std::string word = fsg_model_word_str(out.top.get(), w);
        out.vocabulary.push_back(word);
        if (!in_dictionary(word)) {
            missing.push_back(word);
        }
    }
    if (!missing.empty()) {
        std::string list;
        for (const auto& m : missing) {
            list += (list.empty() ? "'" : ", '") + m + "'";
        }
        throw SpeechError(path + ": words missing from the dictionary: " + list +
                          " (give each a pronunciation in extra_dictionary, e.g. 'cye S AY')");
    }
    std::sort(out.vocabulary.begin(), out.vocabulary.end());
    return out;
}

}  // namespace

Recognizer::Recognizer(const RecognizerConfig& config) : config_(config), impl_(std::make_unique<Impl>())
{
    if (!(config_.confidence_scale > 0)) {
        throw SpeechError("confidence_scale must be > 0, got " + std::to_string(config_.confidence_scale));
    }
    require_file("acoustic model", config_.model);
    require_file("dictionary", config_.dictionary);
    require_file("phone language model", config_.phone_lm);
    if (config_.grammar.empty()) {
        throw SpeechError("no grammar configured (e.g. deploy/speech/commands.gram)");
    }
    if (!std::filesystem::exists(config_.grammar)) {
        throw SpeechError(config_.grammar + ": grammar file does not exist");
    }
    std::vector<std::pair<std::string, std::string>> extra;
    if (!config_.extra_dictionary.empty()) {
        extra = read_extra_dictionary(config_.extra_dictionary);
    }

    LogCapture log;
    impl_->grammar = make_decoder(config_, Search::kGrammar, log);
    impl_->phones = make_decoder(config_, Search::kPhoneLoop, log);
    for (const auto& [word, phones] : extra) {
        if (ps_add_word(impl_->grammar.get(), word.c_str(), phones.c_str(), TRUE) < 0) {
            throw SpeechError(config_.extra_dictionary + ": word '" + word + "' phones '" + phones +
                              "' rejected: " + log.errors());
        }
    }
    if (!config_.keyphrase.empty()) {
        for (const std::string& word : Recognizer::words_of(config_.keyphrase)) {
            char* pron = ps_lookup_word(impl_->grammar.get(), word.c_str());
            const bool known = pron != nullptr;
            ckd_free(pron);
            if (!known) {
                throw SpeechError("keyphrase '" + config_.keyphrase + "': word '" + word +
                                  "' is not in the dictionary (nor in extra_dictionary)");
            }
        }
        impl_->keyword = make_decoder(config_, Search::kKeyphrase, log, extra);
    }
    impl_->decoders = {impl_->grammar.get(), impl_->phones.get()};
    if (impl_->keyword) impl_->decoders.push_back(impl_->keyword.get());

    const float lw = config_.grammar_lw != 0 ? static_cast<float>(config_.grammar_lw) : 6.5f;
    LoadedGrammar g = load_grammar(config_.grammar, config_.top_rule, ps_get_logmath(impl_->grammar.get()), lw, log,
                                   [&](const std::string& word) {
                                       char* pron = ps_lookup_word(impl_->grammar.get(), word.c_str());
                                       const bool found = pron != nullptr;
                                       ckd_free(pron);
                                       return found;
                                   });
    impl_->rules = std::move(g.rules);
    impl_->vocabulary = std::move(g.vocabulary);
    impl_->acceptors = std::move(g.acceptors);
    impl_->top = std::move(g.top_acceptor);
    FsgPtr top = std::move(g.top);
    if (!config_.keyphrase.empty() && !impl_->top.accepts(words_of(config_.keyphrase))) {
        throw SpeechError("keyphrase '" + config_.keyphrase + "' is no sentence of <" + config_.top_rule + "> in " +
                          config_.grammar);
    }
    if (ps_set_fsg(impl_->grammar.get(), "grammar", top.get()) < 0 ||
        ps_set_search(impl_->grammar.get(), "grammar") < 0) {
        throw SpeechError(config_.grammar + ": pocketsphinx refused the grammar: " + log.errors());
    }
}

Recognizer::~Recognizer() = default;

GrammarSummary check_grammar(const std::string& path, const std::string& top_rule,
                             const std::function<bool(const std::string&)>& in_dictionary)
{
    if (!std::filesystem::exists(path)) {
        throw SpeechError(path + ": grammar file does not exist");
    }
    // pocketsphinx's defaults (-logbase 1.0001), as the decoder's own logmath.
    std::unique_ptr<logmath_t, int (*)(logmath_t*)> lmath(logmath_init(1.0001, 0, 0), logmath_free);
    LogCapture log;
    LoadedGrammar g = load_grammar(path, top_rule, lmath.get(), 6.5f, log, in_dictionary);
    return {std::move(g.rules), std::move(g.vocabulary)};
}

const std::vector<std::string>& Recognizer::rules() const { return impl_->rules; }
const std::vector<std::string>& Recognizer::vocabulary() const { return impl_->vocabulary; }

std::string Recognizer::parse(const std::vector<std::string>& words) const
{
    for (const auto& a : impl_->acceptors) {
        if (a.accepts(words)) {
            return a.rule;
        }
    }
    return {};
}

Recognizer::Completion Recognizer::completion(const std::vector<std::string>& words) const
{
    if (words.empty()) {
        return Completion::kIncomplete;
    }
    const auto states = impl_->top.states_after(words);
    if (states.count(impl_->top.final) == 0) {
        return Completion::kIncomplete;
    }
    return impl_->top.can_continue(states) ? Completion::kExtendable : Completion::kFinal;
}

std::vector<std::string> Recognizer::words_of(const std::string& hypothesis)
{
    std::vector<std::string> out;
    std::istringstream in(hypothesis);
    for (std::string w; in >> w;) {
        if (w.front() == '<' || w.front() == '[') {
            continue;
        }
        if (auto paren = w.find('('); paren != std::string::npos && paren > 0) {
            w.erase(paren);
        }
        out.push_back(w);
    }
    return out;
}

double Recognizer::confidence_of(double d) const
{
    return 1.0 / (1.0 + std::exp(-(d - config_.confidence_offset) / config_.confidence_scale));
}

double confidence_of(const RecognizerConfig& c, const Features& f)
{
    const double z = (f.score_per_frame - c.confidence_offset) / c.confidence_scale + c.weight_min_word * f.min_word +
                     c.weight_word_mean * f.word_mean + c.weight_filler * f.filler_excess +
                     c.weight_phones * (f.phone_ratio - 1.0);
    return 1.0 / (1.0 + std::exp(-z));
}

double Recognizer::confidence_of(const Features& f) const { return speech::confidence_of(config_, f); }

double Recognizer::word_confidence_of(double score) const
{
    return 1.0 / (1.0 + std::exp(-(score - config_.word_offset) / config_.word_scale));
}

void Recognizer::begin()
{
    for (ps_decoder_t* ps : impl_->decoders) {
        if (impl_->in_utterance) ps_end_utt(ps);
        ps_start_utt(ps);
    }
    impl_->in_utterance = true;
    impl_->samples = 0;
    impl_->energies.clear();
    impl_->frame_rest.clear();
}

void Recognizer::feed(const int16_t* samples, size_t count)
{
    if (!impl_->in_utterance) {
        begin();
    }
    for (ps_decoder_t* ps : impl_->decoders) {
        ps_process_raw(ps, samples, count, FALSE, FALSE);
    }
    impl_->samples += static_cast<int64_t>(count);
    auto& rest = impl_->frame_rest;
    for (size_t i = 0; i < count; ++i) {
        rest.push_back(samples[i]);
        if (rest.size() == static_cast<size_t>(kSamplesPerFrame)) {
            double sum = 0;
            for (int16_t v : rest) {
                sum += static_cast<double>(v) * v;
            }
            impl_->energies.push_back(10.0 * std::log10(sum / kSamplesPerFrame + 1.0));
            rest.clear();
        }
    }
    if (!impl_->cmn_adapted) {
        impl_->audio.insert(impl_->audio.end(), samples, samples + count);
    }
}

std::string Recognizer::partial()
{
    if (!impl_->in_utterance) {
        return {};
    }
    int32 score = 0;
    const char* hyp = ps_get_hyp(impl_->grammar.get(), &score);
    return hyp != nullptr ? hyp : "";
}

namespace {

// Path and segment scores are in the log base of the decoder with acoustic scores shifted
// right by 10 bits (SENSCR_SHIFT); undo both to get natural-log likelihoods.
constexpr double kSenscrScale = 1024.0;

// The keyphrase search's best detection so far (each keeps the best score of its frames),
// log10 of p(phrase) / p(phone loop); Features::kNoKeyphrase without one. PocketSphinx
// stores a detection's score less its KWS_MAX (1500), which its -kws_threshold does not
// see: added back, the score is the ratio that threshold is compared with (a test asks
// PocketSphinx's own search a decade either side of it).
double keyphrase_score(ps_decoder_t* keyword)
{
    constexpr int32 kKwsMax = 1500;
    double best = Features::kNoKeyphrase;
    for (ps_seg_t* seg = ps_seg_iter(keyword); seg != nullptr; seg = ps_seg_next(seg)) {
        int32 ascr = 0, lscr = 0, lback = 0;
        const int32 prob = ps_seg_prob(seg, &ascr, &lscr, &lback) + kKwsMax;
        best = std::max(best, kSenscrScale * logmath_log_to_ln(ps_get_logmath(keyword), prob) / std::log(10.0));
    }
    return best;
}

}  // namespace

bool Recognizer::keyphrase_heard()
{
    return impl_->in_utterance && impl_->keyword &&
           keyphrase_score(impl_->keyword.get()) >= config_.keyphrase_threshold;
}

Decoded Recognizer::end()
{
    Decoded out;
    if (!impl_->in_utterance) {
        return out;
    }
    impl_->in_utterance = false;
    ps_decoder_t* g = impl_->grammar.get();
    ps_decoder_t* p = impl_->phones.get();
    for (ps_decoder_t* ps : impl_->decoders) {
        ps_end_utt(ps);
    }
    if (!impl_->cmn_adapted) {
        impl_->cmn_adapted = true;
        std::vector<int16_t> audio = std::move(impl_->audio);
        impl_->audio.clear();
        for (ps_decoder_t* ps : impl_->decoders) {
            ps_start_utt(ps);
            ps_process_raw(ps, audio.data(), audio.size(), FALSE, TRUE);
            ps_end_utt(ps);
        }
    }
    out.frames = ps_get_n_frames(g);
    int32 gscore = 0, pscore = 0;
    const char* hyp = ps_get_hyp(g, &gscore);
    ps_get_hyp(p, &pscore);
    out.grammar_score = kSenscrScale * logmath_log_to_ln(ps_get_logmath(g), gscore);
    out.phone_score = kSenscrScale * logmath_log_to_ln(ps_get_logmath(p), pscore);
    // Segments of both paths: frames (utterance-relative) and acoustic scores in nat.
    struct Seg {
        std::string word;
        int sf = 0, ef = 0;  // inclusive
        double ascr = 0;
    };
    const auto segments = [&](ps_decoder_t* ps) {
        std::vector<Seg> segs;
        int base = -1;
        for (ps_seg_t* seg = ps_seg_iter(ps); seg != nullptr; seg = ps_seg_next(seg)) {
            Seg x;
            ps_seg_frames(seg, &x.sf, &x.ef);
            // PocketSphinx numbers segment frames across utterances (with an offset that
            // is not the sum of their frame counts); the best path covers the whole
            // utterance, so its first segment starts at the utterance's frame 0.
            if (base < 0) {
                base = x.sf;
            }
            x.sf -= base;
            x.ef -= base;
            int32 ascr = 0, lscr = 0, lback = 0;
            ps_seg_prob(seg, &ascr, &lscr, &lback);
            x.ascr = kSenscrScale * logmath_log_to_ln(ps_get_logmath(ps), ascr);
            const char* w = ps_seg_word(seg);
            x.word = w != nullptr ? w : "";
            segs.push_back(std::move(x));
        }
        return segs;
    };
    std::vector<Seg> gsegs, psegs;
    if (hyp != nullptr) {
        gsegs = segments(g);
        psegs = segments(p);
    }
    const auto is_filler_word = [](const std::string& w) {
        return w.empty() || w.front() == '<' || w.front() == '[' || w == "(NULL)";  // <s>, <sil>, [NOISE] ...
    };
    const auto is_nonspeech_phone = [](const std::string& ph) { return ph == "SIL" || (!ph.empty() && ph.front() == '+'); };
    // The phone loop's acoustic score over frames [sf, ef], its segments prorated by overlap.
    const auto phone_score_over = [&](int sf, int ef) {
        double sum = 0;
        for (const auto& ph : psegs) {
            const int a = std::max(sf, ph.sf), b = std::min(ef, ph.ef);
            if (a <= b) {
                sum += ph.ascr * (b - a + 1) / (ph.ef - ph.sf + 1);
            }
        }
        return sum;
    };
    std::vector<std::string> texts;
    int grammar_nonword_frames = 0, grammar_phones = 0;
    for (const auto& seg : gsegs) {
        if (is_filler_word(seg.word)) {
            grammar_nonword_frames += seg.ef - seg.sf + 1;
            continue;
        }
        std::string text = seg.word;
        if (auto paren = text.find('('); paren != std::string::npos) {
            text.erase(paren);  // alternate pronunciation "word(2)"
        }
        if (char* pron = ps_lookup_word(g, seg.word.c_str()); pron != nullptr) {
            std::istringstream phones(pron);
            for (std::string ph; phones >> ph;) {
                ++grammar_phones;
            }
            ckd_free(pron);
        }
        WordSpan w{text, static_cast<int64_t>(seg.sf) * kSamplesPerFrame,
                   static_cast<int64_t>(seg.ef + 1) * kSamplesPerFrame, 0, 0};
        const int n = seg.ef - seg.sf + 1;
        w.score_per_frame = n > 0 ? (seg.ascr - phone_score_over(seg.sf, seg.ef)) / n : 0;
        w.confidence = word_confidence_of(w.score_per_frame);
        out.words.push_back(w);
        texts.push_back(text);
    }
    int loop_nonspeech_frames = 0, loop_phones = 0;
    for (const auto& seg : psegs) {
        if (is_nonspeech_phone(seg.word)) {
            loop_nonspeech_frames += seg.ef - seg.sf + 1;
        } else {
            ++loop_phones;
        }
    }
    for (const auto& t : texts) {
        out.text += (out.text.empty() ? "" : " ") + t;
    }
    out.parse = parse(texts);
    if (out.frames > 0 && hyp != nullptr) {
        out.score_per_frame = (out.grammar_score - out.phone_score) / out.frames;
        Features& f = out.features;
        f.score_per_frame = out.score_per_frame;
        f.min_word = 0;
        double weighted = 0;
        int64_t word_samples = 0;
        for (size_t i = 0; i < out.words.size(); ++i) {
            const auto& w = out.words[i];
            f.min_word = i == 0 ? w.score_per_frame : std::min(f.min_word, w.score_per_frame);
            weighted += w.score_per_frame * static_cast<double>(w.end_sample - w.start_sample);
            word_samples += w.end_sample - w.start_sample;
        }
        f.word_mean = word_samples > 0 ? weighted / static_cast<double>(word_samples) : 0;
        f.filler_excess = static_cast<double>(grammar_nonword_frames - loop_nonspeech_frames) / out.frames;
        f.phone_ratio = static_cast<double>(grammar_phones) / std::max(1, loop_phones);
        if (!impl_->energies.empty()) {
            std::vector<double> e = impl_->energies;
            std::sort(e.begin(), e.end());
            f.snr_db = e[e.size() * 9 / 10] - e[e.size() / 10];
        }
        out.confidence = confidence_of(f);
    }
    out.accepted = !out.words.empty() && out.confidence >= config_.confidence_threshold;
    if (impl_->keyword) {
        out.features.keyphrase = keyphrase_score(impl_->keyword.get());
        out.keyphrase_heard = out.features.keyphrase >= config_.keyphrase_threshold;
    }
    // A heard keyphrase is that command, whatever the grammar made of the audio, unless the
    // grammar heard it too (with an address: "yellow robot stop" stays addressed).
    if (out.keyphrase_heard && !(out.accepted && out.parse == parse(words_of(config_.keyphrase)))) {
        out.words.clear();
        for (const std::string& w : words_of(config_.keyphrase)) {
            out.words.push_back({w, 0, static_cast<int64_t>(out.frames) * kSamplesPerFrame, 0, 1.0});
        }
        out.text = config_.keyphrase;
        out.parse = parse(words_of(config_.keyphrase));
        out.accepted = true;
    }
    return out;
}

Decoded Recognizer::decode(const std::vector<int16_t>& samples)
{
    begin();
    feed(samples.data(), samples.size());
    return end();
}

}  // namespace pbi::speech
