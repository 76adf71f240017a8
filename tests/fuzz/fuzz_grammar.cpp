// The JSGF command grammar (deploy/speech/*.gram): what pbi-speech runs on it, through its
// own loading function, speech::check_grammar (the grammar part of the Recognizer's
// construction, without the acoustic model: sphinxbase's jsgf_parse_file, every public rule
// compiled by jsgf_build_fsg, the public rules put in file order, the top rule's words looked
// up in the dictionary). The dictionary is the one pbi-speech uses (cmudict-en-us plus
// deploy/speech/extra.dict), read once; the top rule is <command>, as deployed.
#include "harness.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>

#include "speech/recognizer.hpp"

namespace {

// The words of the dictionary pbi-speech loads (alternates "word(2)" under their word),
// sorted in one flat block: 135,000 small strings would make every LeakSanitizer check
// (one per input that leaks in sphinxbase, see the end) scan as many heap chunks.
class Dictionary {
public:
    Dictionary() {
        std::vector<std::string> words;
        for (const std::string& path : {std::string("/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict"),
                                        std::string(PBI_SOURCE_DIR) + "/deploy/speech/extra.dict"}) {
            std::ifstream in(path);
            for (std::string line; std::getline(in, line);) {
                if (line.empty() || line[0] == ';' || line[0] == '#') continue;
                std::string word = line.substr(0, line.find_first_of(" \t"));
                if (auto paren = word.find('('); paren != std::string::npos && paren > 0) word.erase(paren);
                if (!word.empty()) words.push_back(std::move(word));
            }
        }
        std::sort(words.begin(), words.end());
        words.erase(std::unique(words.begin(), words.end()), words.end());
        for (const auto& w : words) {
            starts_.push_back(static_cast<std::uint32_t>(blob_.size()));
            blob_ += w;
        }
        starts_.push_back(static_cast<std::uint32_t>(blob_.size()));
    }
    bool has(const std::string& w) const {
        std::size_t lo = 0, hi = starts_.size() - 1;
        while (lo < hi) {
            const std::size_t mid = (lo + hi) / 2;
            const int c = word(mid).compare(w);
            if (c == 0) return true;
            if (c < 0) lo = mid + 1; else hi = mid;
        }
        return false;
    }
    std::size_t size() const { return starts_.size() - 1; }

private:
    std::string_view word(std::size_t i) const {
        return std::string_view(blob_).substr(starts_[i], starts_[i + 1] - starts_[i]);
    }
    std::string blob_;
    std::vector<std::uint32_t> starts_;
};

const Dictionary& dictionary() {
    static const Dictionary d;
    return d;
}

int run(const std::uint8_t* data, std::size_t size) {
    const std::string path = pbi::fuzz::scratch_file("grammar", data, size);
    const auto& dict = dictionary();
    if (dict.size() < 100000) __builtin_trap();  // cmudict-en-us missing: the harness would test nothing
    std::set<std::string> looked_up;
    try {
        const pbi::speech::GrammarSummary g = pbi::speech::check_grammar(path, "command", [&](const std::string& w) {
            looked_up.insert(w);
            return dict.has(w);
        });
        // What is accepted: the top rule among the public rules, each listed once; a sorted
        // vocabulary of words the dictionary has, every one of them looked up.
        const std::set<std::string> rules(g.rules.begin(), g.rules.end());
        if (rules.size() != g.rules.size() || rules.count("command") == 0) __builtin_trap();
        if (!std::is_sorted(g.vocabulary.begin(), g.vocabulary.end())) __builtin_trap();
        for (const auto& w : g.vocabulary) {
            if (w.empty() || !dict.has(w) || looked_up.count(w) == 0) __builtin_trap();
        }
    } catch (const pbi::speech::SpeechError&) {
    }
    return 0;
}

std::vector<std::string> seeds() {
    return {
        pbi::fuzz::repo_file("deploy/speech/commands.gram"),
        pbi::fuzz::repo_file("deploy/speech/arm.gram"),
        // The JSGF features our grammars do not use yet: weights, tags, + and *, <NULL> /
        // <VOID>, qualified names, an import, right recursion.
        "#JSGF V1.0;\ngrammar g;\npublic <command> = /2/ go {go} | /0.5/ stop | <NULL> | <VOID>;\n",
        "#JSGF V1.0 UTF-8 en;\ngrammar g.x;\n<n> = one | two;\npublic <command> = (go <n>)+ [stop]* <g.x.n>;\n",
        "#JSGF V1.0;\ngrammar g;\nimport <other.rule>;\npublic <command> = go <rule>;\n",
        "#JSGF V1.0;\ngrammar g;\n<r> = go [<r>];\npublic <command> = <r> stop;\n",
        "#JSGF V1.0;\ngrammar g;\n/* a comment */ public <command> = yes | no; // one\npublic <other> = xyzzy;\n",
    };
}

}  // namespace

PBI_FUZZ_TARGET(grammar, run, seeds)

// sphinxbase 0.8 leaks on the error paths of its JSGF code: the bison parser drops the
// token strings its scanner strdup()ed on a syntax error, and a failed jsgf_build_fsg
// (undefined rule, left recursion) returns without popping its rule stack. That is one
// failed load per pbi-speech start (which then exits 2), tens of bytes, in a library we do
// not build, and its frames carry no symbols to suppress more narrowly: memory allocated
// inside libsphinxbase is exempt from LeakSanitizer here (the fuzzer and the regression
// test link this file); a leak of our own allocations still counts, and our sphinxbase
// objects are owned by unique_ptrs (jsgf_grammar_free, fsg_model_free). README.md lists it.
extern "C" const char* __lsan_default_suppressions() { return "leak:libsphinxbase.so\n"; }
