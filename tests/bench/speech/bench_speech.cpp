// pbi-bench-speech: recognition accuracy, rejection, real-time factor and delay of the
// speech pipeline (EnergyVad + Recognizer, as pbi-speech runs it) on a corpus made here:
// command sentences of the grammar and non-command sentences, rendered by flite voices
// (slt, rms, awb, kal16) and espeak-ng voices, clean and with white or pink noise mixed
// in at 20 and 10 dB SNR (seeded generator; SNR against the power of the loud frames),
// plus the real recording goforward.raw. Each utterance is streamed in 20 ms chunks
// between 0.5 s and 1.0 s of (noisy) silence.
//
// Per condition: sentence accuracy (accepted text == reference, "goto" read as "go to"),
// word accuracy of the decoded words (1 - (S+D+I)/N, Levenshtein), false-reject rate of
// commands, false-accept rate of non-commands, real-time factor (decode CPU / audio), and
// delay from the true end of speech to the event (audio time until the VAD closes plus the
// compute of that push), median and p90.
//
// Each (voice, condition) is a task with a Recognizer of its own (live CMN starts afresh,
// as with a new microphone) and its own noise seed; --jobs N runs the tasks in N worker
// processes (fork), which write their records to files the parent merges, so the figures
// do not depend on N (RTF and delays do, on a loaded machine).
//
// Rejection: every utterance's confidence features (Recognizer Features) are kept. A
// logistic regression on them (class-balanced, Newton's method) is fitted here on the
// even-numbered command and non-command sentences, every condition, of every voice (the
// sentence split: tested on the odd sentences of the same voices, so not held out), or
// with --fit-voices of those voices only, tested on the odd sentences of the other voices:
// neither the voice nor the sentence of a test record was in the fit, and only these
// figures are called held out (fitted_heldout_*; the others fitted_sentence_split_*).
// The configured model (RecognizerConfig defaults, or the --confidence-*/--weight-* flags)
// is measured on the same test split, each record counted by where it stands to the
// configured model's own fit (kConfiguredFitVoices): in-sample (insample_*), its voice or
// its sentence new to it (newvoice_*, newsentence_*), or neither in the fit (heldout_*); a
// figure with no record is not printed. The fitted coefficients are printed in config form
// (confidence.offset/scale/weight_*). --save-records keeps every utterance's features,
// --load-records refits and re-scores them without decoding.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "speech/audio.hpp"
#include "speech/recognizer.hpp"
#include "speech/stream.hpp"
#include "noise.hpp"
#include "synth.hpp"

using namespace pbi::speech;

namespace {

const std::vector<std::string> kCommands = {
    "stop", "yellow robot stop", "go there", "go this way", "yellow robot go there", "move there",
    "go to that", "green robot go there", "cye go there", "move forward", "go backward", "go right",
    "go left", "move back", "black robot move left", "go", "go home", "robot go home", "vacuum on",
    "vacuum off", "yellow robot vacuum on", "turn", "turn right", "turn left", "green robot turn left",
    "cover area", "sweep this area", "program one", "program two", "program three", "program five",
    "program ten", "complete", "complete program one", "execute program one", "execute program two",
    "execute program seven", "yes", "no", "accept", "decline", "go that way", "cye stop",
};
const std::vector<std::string> kNonCommands = {
    "the weather is nice today", "i would like a cup of coffee", "please open the window",
    "what time is the meeting", "my sister lives in boston", "this book is very interesting",
    "can you hear the music", "we are having pasta for dinner", "the train leaves at noon",
    "she bought a new bicycle", "where did you park the car", "it might rain tomorrow",
    "the children played in the garden", "he forgot his umbrella", "let us watch a movie tonight",
    "the store closes early on sunday",
    // Added with the keyphrase search (issue 30), after every setting was chosen on the 16
    // above: words that sound like "stop" ("stock", "shop"), for false stops on sentences
    // no fit or choice saw.
    "put it on the top shelf", "a drop of rain fell", "the shop opens at nine", "we took a long walk",
    "he stepped over the dog", "the stock market fell again", "i lost my watch", "she plays the oboe",
    "the bus was late today", "a stone in my shoe", "turn the page slowly please", "the soup is hot",
    "they stayed at a hotel", "my laptop is broken", "the star was bright", "the doctor will see you now",
};

std::vector<std::string> split(const std::string& s)
{
    std::istringstream in(s);
    std::vector<std::string> w;
    for (std::string x; in >> x;) {
        w.push_back(x);
    }
    return w;
}

// The words of a sentence as scored: the grammar spells "go to" also as "goto" (the same
// phones, G OW T UW, and the same parse), so "goto that" for "go to that" is no error.
std::vector<std::string> scored_words(const std::string& s)
{
    std::vector<std::string> out;
    for (auto& w : split(s)) {
        if (w == "goto") {
            out.insert(out.end(), {"go", "to"});
        } else {
            out.push_back(std::move(w));
        }
    }
    return out;
}

bool same_sentence(const std::string& a, const std::string& b) { return scored_words(a) == scored_words(b); }

// The configured model (RecognizerConfig's confidence defaults, deploy/speech.yaml's
// `confidence:`, commit 0c4b1a6) was fitted by this bench on every sentence of these six
// voices, clean, pink and white 20 dB (tests/bench/speech/README.md, "topn 8 and the model
// refitted on it"): its figures on them are in-sample. Every sentence: the first
// kConfiguredFitCommands of kCommands and kConfiguredFitNonCommands of kNonCommands (all
// there were). espeak:en-us+f3 came later: its voice was in no fit, its sentences were.
// A record counts in a figure called held out for the configured model only when neither
// its voice nor its sentence is here. Refitting the configured model means updating these.
const std::vector<std::string> kConfiguredFitVoices = {"slt", "rms", "awb", "kal16", "espeak:en-us", "espeak:en"};
constexpr size_t kConfiguredFitCommands = 43, kConfiguredFitNonCommands = 16;

size_t edit_distance(const std::vector<std::string>& a, const std::vector<std::string>& b)
{
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) {
        prev[j] = j;
    }
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

struct Item {
    std::string ref;
    bool command;
    bool even;                   // even-numbered sentence (the fit side of the splits)
    std::vector<int16_t> clean;  // trimmed to its loud span
};

// One decoded item, for fitting and evaluating a rejection model afterwards.
// Worker processes (--jobs) send these to the parent as text lines (serialize/parse).
struct Record {
    std::string voice;
    std::string table_key;
    std::string ref;
    bool command = false;
    bool even = false;  // even-numbered sentence (the records' "train" column)
    double audio_s = 0, cpu_s = 0;
    double delay_ms = NAN;  // of the first final utterance; NaN without one
    std::string decoded;    // every final utterance's words
    std::string accepted;   // the accepted utterances' words
    std::vector<std::pair<Features, std::string>> utterances;  // features, text
};

// The position of a record's sentence in kCommands or kNonCommands; -1 when it is in
// neither (records loaded from a file made with other sentences).
long sentence_index(const Record& r)
{
    const auto& list = r.command ? kCommands : kNonCommands;
    const auto at = std::find(list.begin(), list.end(), r.ref);
    return at == list.end() ? -1 : static_cast<long>(at - list.begin());
}

// An even-numbered sentence: the fit side of both splits (the same sentence text is even
// for every voice, so the odd ones were in no fit of this run).
bool even_sentence(const Record& r)
{
    const long k = sentence_index(r);
    return k < 0 ? r.even : k % 2 == 0;
}

// Where a record stands to the configured model's fit (kConfiguredFitVoices): both its
// voice and its sentence in it (in-sample), one of them new, or neither (held out).
enum Sample : size_t { kInSample, kNewVoice, kNewSentence, kHeldOut, kNumSamples };
// The figure names and the table's column prefixes.
const std::array<const char*, kNumSamples> kSampleNames = {"insample", "newvoice", "newsentence", "heldout"};
const std::array<const char*, kNumSamples> kSampleColumns = {"in", "nv", "ns", "ho"};
const std::array<const char*, kNumSamples> kSampleMeanings = {
    "voice and sentence in its fit, in-sample", "voice in no fit of it, sentence in its fit",
    "voice in its fit, sentence in no fit of it", "neither voice nor sentence in a fit of it, held out"};
// `fit_known` false (a model set by flags): every record counts as in-sample, as nothing
// says which voices and sentences that model was fitted on. So does a sentence not in the
// lists (it may have been in the fit).
Sample configured_sample(const Record& r, bool fit_known)
{
    if (!fit_known) {
        return kInSample;
    }
    const bool voice_in =
        std::find(kConfiguredFitVoices.begin(), kConfiguredFitVoices.end(), r.voice) != kConfiguredFitVoices.end();
    const long k = sentence_index(r);
    const bool sentence_in =
        k < 0 || static_cast<size_t>(k) < (r.command ? kConfiguredFitCommands : kConfiguredFitNonCommands);
    return voice_in ? (sentence_in ? kInSample : kNewSentence) : (sentence_in ? kNewVoice : kHeldOut);
}

// The model form of RecognizerConfig: 1, d, min_word, word_mean, filler_excess,
// phone_ratio - 1. `--fit-features` picks which of the last five the fit may use (the
// others are held at 0).
constexpr int kNumFeatures = 6;
const std::array<const char*, kNumFeatures> kFeatureNames = {"1", "d", "min_word", "word_mean", "filler", "phones"};
std::array<bool, kNumFeatures> g_fit_features = {true, true, true, true, true, true};
std::array<double, kNumFeatures> feature_vector(const Features& f)
{
    std::array<double, kNumFeatures> v = {1.0, f.score_per_frame, f.min_word, f.word_mean, f.filler_excess,
                                          f.phone_ratio - 1.0};
    for (size_t k = 0; k < v.size(); ++k) {
        v[k] = g_fit_features[k] ? v[k] : 0.0;
    }
    return v;
}

double logistic(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// Class-balanced L2-regularised logistic regression by Newton's method.
std::array<double, kNumFeatures> fit_logistic(const std::vector<std::array<double, kNumFeatures>>& x,
                                              const std::vector<int>& y)
{
    std::array<double, kNumFeatures> b{};
    double n_pos = 0, n_neg = 0;
    for (int v : y) {
        (v ? n_pos : n_neg) += 1;
    }
    if (n_pos == 0 || n_neg == 0) {
        return b;
    }
    const double w_pos = 0.5 * static_cast<double>(y.size()) / n_pos, w_neg = 0.5 * static_cast<double>(y.size()) / n_neg;
    const double lambda = 1.0;
    for (int iter = 0; iter < 50; ++iter) {
        double grad[kNumFeatures] = {}, hess[kNumFeatures][kNumFeatures] = {};
        for (size_t i = 0; i < x.size(); ++i) {
            double z = 0;
            for (int k = 0; k < kNumFeatures; ++k) {
                z += b[static_cast<size_t>(k)] * x[i][static_cast<size_t>(k)];
            }
            const double p = logistic(z), w = y[i] ? w_pos : w_neg;
            for (int k = 0; k < kNumFeatures; ++k) {
                grad[k] += w * (p - y[i]) * x[i][static_cast<size_t>(k)];
                for (int l = 0; l < kNumFeatures; ++l) {
                    hess[k][l] += w * p * (1 - p) * x[i][static_cast<size_t>(k)] * x[i][static_cast<size_t>(l)];
                }
            }
        }
        for (int k = 1; k < kNumFeatures; ++k) {
            grad[k] += lambda * b[static_cast<size_t>(k)];
            hess[k][k] += lambda;
        }
        hess[0][0] += 1e-9;
        // Solve hess * step = grad (Gaussian elimination with partial pivoting).
        double a[kNumFeatures][kNumFeatures + 1];
        for (int k = 0; k < kNumFeatures; ++k) {
            for (int l = 0; l < kNumFeatures; ++l) {
                a[k][l] = hess[k][l];
            }
            a[k][kNumFeatures] = grad[k];
        }
        for (int c = 0; c < kNumFeatures; ++c) {
            int piv = c;
            for (int r = c + 1; r < kNumFeatures; ++r) {
                if (std::abs(a[r][c]) > std::abs(a[piv][c])) {
                    piv = r;
                }
            }
            std::swap(a[c], a[piv]);
            for (int r = 0; r < kNumFeatures; ++r) {
                if (r != c && a[c][c] != 0) {
                    const double m = a[r][c] / a[c][c];
                    for (int l = c; l <= kNumFeatures; ++l) {
                        a[r][l] -= m * a[c][l];
                    }
                }
            }
        }
        double change = 0;
        for (int k = 0; k < kNumFeatures; ++k) {
            const double step = a[k][k] != 0 ? a[k][kNumFeatures] / a[k][k] : 0;
            b[static_cast<size_t>(k)] -= step;
            change = std::max(change, std::abs(step));
        }
        if (change < 1e-8) {
            break;
        }
    }
    return b;
}

// Rejection on a set of records: commands and how many were rejected, non-commands and
// how many were accepted.
struct Counts {
    int commands = 0, rejected = 0, non_commands = 0, accepted = 0;
    void add(bool command, bool accepted_any)
    {
        if (command) {
            ++commands;
            rejected += !accepted_any;
        } else {
            ++non_commands;
            accepted += accepted_any;
        }
    }
    Counts& operator+=(const Counts& o)
    {
        commands += o.commands;
        rejected += o.rejected;
        non_commands += o.non_commands;
        accepted += o.accepted;
        return *this;
    }
    double fr() const { return 100.0 * rejected / std::max(1, commands); }
    double fa() const { return 100.0 * accepted / std::max(1, non_commands); }
};

struct Stats {
    int commands = 0, sentences_right = 0, false_rejects = 0;
    int non_commands = 0, false_accepts = 0;
    // The test split (odd sentences; with --fit-voices, of the other voices): the
    // configured model by where each record stands to its fit, and the model fitted here.
    int test = 0, fit_right = 0;
    std::array<Counts, kNumSamples> configured;
    Counts fitted;
    size_t ref_words = 0, word_errors = 0;
    double audio_s = 0, cpu_s = 0;
    std::vector<double> delays_ms;
};

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) {
        return NAN;
    }
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size())))];
}

VadConfig g_vad;
// Every sentence rendered one word at a time with 75 ms of silence between the words (as
// a person who pauses, and as the unit and process tests' sessions are made).
bool g_word_by_word = false;

// Streams one item (lead silence, speech, tail silence; noise mixed in) through a
// StreamRecognizer in 20 ms pushes, as pbi-speech does.
Record run_item(Recognizer& rec, const Item& item, const std::string& cond, std::mt19937& rng, bool verbose)
{
    Record record;
    const size_t lead = 8000;
    const size_t speech_end = lead + item.clean.size();
    const std::vector<int16_t> audio = testing::in_condition(item.clean, lead, 16000, cond, rng);
    StreamRecognizer stream(rec, g_vad);
    std::vector<Utterance> finals;
    double cpu = 0;
    for (size_t i = 0; i < audio.size(); i += 320) {
        const size_t n = std::min<size_t>(320, audio.size() - i);
        const auto t = std::chrono::steady_clock::now();
        auto out = stream.push(audio.data() + i, n, static_cast<int64_t>(i) * 62500);
        const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
        cpu += dt;
        for (auto& u : out) {
            if (u.final) {
                if (finals.empty()) {
                    const double audio_delay = (static_cast<double>(i + n) - static_cast<double>(speech_end)) / 16.0;
                    record.delay_ms = audio_delay + dt * 1000;
                }
                finals.push_back(std::move(u));
            }
        }
    }
    for (auto& u : stream.finish()) {
        finals.push_back(std::move(u));
    }
    record.audio_s = static_cast<double>(audio.size()) / 16000;
    record.cpu_s = cpu;
    double dmax = -1e9;
    for (const auto& u : finals) {
        record.decoded += (record.decoded.empty() ? "" : " ") + u.text;
        if (u.accepted) {
            record.accepted += (record.accepted.empty() ? "" : " ") + u.text;
        }
        dmax = std::max(dmax, u.score_per_frame);
        record.utterances.emplace_back(u.features, u.text);
    }
    record.ref = item.ref;
    record.command = item.command;
    record.even = item.even;
    if (verbose) {
        std::string line;
        char buf[512];
        std::snprintf(buf, sizeof buf, "  %-6s %-9s %-34s -> %-30s %s d=%.2f dly=%.0f", item.command ? "cmd" : "non",
                      cond.c_str(), item.ref.c_str(), record.decoded.c_str(),
                      record.accepted.empty() ? "rejected" : "accepted", dmax, record.delay_ms);
        line += buf;
        for (const auto& u : finals) {
            std::snprintf(buf, sizeof buf,
                          " [d=%.3f min_word=%.3f word_mean=%.3f filler=%.3f phones=%.3f snr=%.0f keyphrase=%.1f%s words=",
                          u.features.score_per_frame, u.features.min_word, u.features.word_mean,
                          u.features.filler_excess, u.features.phone_ratio, u.features.snr_db, u.features.keyphrase,
                          u.keyphrase_heard ? " (heard)" : "");
            line += buf;
            for (const auto& w : u.words) {
                std::snprintf(buf, sizeof buf, "%s:%.3f,", w.text.c_str(), w.confidence);
                line += buf;
            }
            line += "]";
        }
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    }
    return record;
}

// Records as text: one "R" line (tab-separated) and one "U" line per utterance.
void serialize(std::ostream& out, const Record& r)
{
    out.precision(17);
    out << "R\t" << r.voice << '\t' << r.table_key << '\t' << r.ref << '\t' << r.command << '\t' << r.even << '\t'
        << r.audio_s << '\t' << r.cpu_s << '\t' << r.delay_ms << '\t' << r.decoded << '\t' << r.accepted << '\t'
        << r.utterances.size() << '\n';
    for (const auto& [f, text] : r.utterances) {
        out << "U\t" << f.score_per_frame << '\t' << f.min_word << '\t' << f.word_mean << '\t' << f.filler_excess << '\t'
            << f.phone_ratio << '\t' << f.snr_db << '\t' << text << '\t' << f.keyphrase << '\n';
    }
}

std::vector<std::string> split_tabs(const std::string& line)
{
    std::vector<std::string> out;
    size_t a = 0;
    for (size_t b; (b = line.find('\t', a)) != std::string::npos; a = b + 1) {
        out.push_back(line.substr(a, b - a));
    }
    out.push_back(line.substr(a));
    return out;
}

std::vector<Record> parse_records(std::istream& in)
{
    std::vector<Record> out;
    for (std::string line; std::getline(in, line);) {
        const auto f = split_tabs(line);
        if (f[0] == "R" && f.size() == 12) {
            Record r;
            r.voice = f[1];
            r.table_key = f[2];
            r.ref = f[3];
            r.command = f[4] == "1";
            r.even = f[5] == "1";
            r.audio_s = std::stod(f[6]);
            r.cpu_s = std::stod(f[7]);
            r.delay_ms = f[8] == "nan" || f[8] == "-nan" ? NAN : std::stod(f[8]);
            r.decoded = f[9];
            r.accepted = f[10];
            out.push_back(std::move(r));
        } else if (f[0] == "U" && (f.size() == 8 || f.size() == 9) && !out.empty()) {  // 8: before keyphrases
            Features x;
            x.score_per_frame = std::stod(f[1]);
            x.min_word = std::stod(f[2]);
            x.word_mean = std::stod(f[3]);
            x.filler_excess = std::stod(f[4]);
            x.phone_ratio = std::stod(f[5]);
            x.snr_db = std::stod(f[6]);
            if (f.size() == 9) x.keyphrase = std::stod(f[8]);
            out.back().utterances.emplace_back(x, f[7]);
        } else {
            throw std::runtime_error("bench records: malformed line '" + line + "'");
        }
    }
    return out;
}

struct Task {
    std::string voice, cond;
};

// One (voice, condition) with a Recognizer of its own (a new microphone: live CMN starts
// from the model's means) and a noise generator seeded by the task, so that the figures
// do not depend on how the tasks are spread over workers.
std::vector<Record> run_task(const RecognizerConfig& rc, const Task& task, size_t n_cmd, size_t n_non, bool verbose)
{
    std::vector<Item> items;
    for (size_t i = 0; i < n_cmd; ++i) {
        const size_t k = i * kCommands.size() / n_cmd;
        items.push_back({kCommands[k], true, k % 2 == 0, {}});
    }
    for (size_t k = 0; k < n_non; ++k) {
        items.push_back({kNonCommands[k], false, k % 2 == 0, {}});
    }
    for (auto& it : items) {
        if (g_word_by_word) {
            testing::append_words(it.clean, split(it.ref), task.voice);
            continue;
        }
        const auto s = testing::synthesize(it.ref, task.voice);
        const auto [a, b] = testing::loud_span(s, 30.0);
        it.clean.assign(s.begin() + static_cast<std::ptrdiff_t>(a), s.begin() + static_cast<std::ptrdiff_t>(b));
    }
    Recognizer rec(rc);
    std::seed_seq seed(task.voice.begin(), task.voice.end());
    std::vector<uint32_t> s1(1);
    seed.generate(s1.begin(), s1.end());
    std::mt19937 rng(s1[0] ^ static_cast<uint32_t>(std::hash<std::string>{}(task.cond)) ^ 20261213u);
    const std::string family =
        std::string(task.voice.rfind("espeak:", 0) == 0 ? "espeak" : "flite") + (g_word_by_word ? "-words" : "");
    std::vector<Record> out;
    for (const auto& it : items) {
        Record r = run_item(rec, it, task.cond, rng, verbose);
        r.voice = task.voice;
        r.table_key = family + "_" + task.cond;
        out.push_back(std::move(r));
    }
    std::fprintf(stderr, "done voice=%s cond=%s\n", task.voice.c_str(), task.cond.c_str());
    return out;
}

// Runs the tasks in `jobs` worker processes (task i in worker i % jobs), each writing its
// records to a file of its own; returns all records, in task order.
std::vector<Record> run_tasks(const RecognizerConfig& rc, const std::vector<Task>& tasks, size_t n_cmd, size_t n_non,
                              bool verbose, int jobs)
{
    if (jobs <= 1) {
        std::vector<Record> all;
        for (const auto& t : tasks) {
            auto r = run_task(rc, t, n_cmd, n_non, verbose);
            all.insert(all.end(), r.begin(), r.end());
        }
        return all;
    }
    const auto dir = testing::scratch_dir();
    std::vector<pid_t> pids;
    std::fflush(stdout);
    for (int w = 0; w < jobs; ++w) {
        const pid_t pid = ::fork();
        if (pid < 0) {
            throw std::runtime_error("fork failed");
        }
        if (pid == 0) {
            int rc_exit = 0;
            try {
                for (size_t t = static_cast<size_t>(w); t < tasks.size(); t += static_cast<size_t>(jobs)) {
                    std::ofstream out(dir / ("task-" + std::to_string(t) + ".txt"));
                    for (const auto& r : run_task(rc, tasks[t], n_cmd, n_non, verbose)) {
                        serialize(out, r);
                    }
                    if (!out) {
                        throw std::runtime_error("cannot write a task's records");
                    }
                }
            } catch (const std::exception& e) {
                std::fprintf(stderr, "worker %d: %s\n", w, e.what());
                rc_exit = 1;
            }
            std::fflush(stdout);
            ::_exit(rc_exit);
        }
        pids.push_back(pid);
    }
    bool ok = true;
    for (pid_t pid : pids) {
        int status = 0;
        ::waitpid(pid, &status, 0);
        ok = ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
    }
    if (!ok) {
        throw std::runtime_error("a bench worker failed");
    }
    std::vector<Record> all;
    for (size_t t = 0; t < tasks.size(); ++t) {
        const auto path = dir / ("task-" + std::to_string(t) + ".txt");
        std::ifstream in(path);
        auto r = parse_records(in);
        all.insert(all.end(), r.begin(), r.end());
        std::filesystem::remove(path);
    }
    return all;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App cli{"pbi-bench-speech: accuracy, rejection, real-time factor and delay of pbi-speech's recognizer"};
    bool quick = false, verbose = false;
    int jobs = 1;
    std::string grammar = std::string(PBI_SOURCE_DIR) + "/deploy/speech/commands.gram";
    std::string extra = std::string(PBI_SOURCE_DIR) + "/deploy/speech/extra.dict";
    RecognizerConfig rc;
    cli.add_flag("--quick", quick, "one flite voice, 8 commands, 4 non-commands, clean and pink 20 dB (< 1 min)");
    cli.add_flag("--verbose", verbose, "one line per utterance");
    cli.add_flag("--word-by-word", g_word_by_word,
                 "synthesize each sentence one word at a time, 75 ms apart (tables flite-words_*, espeak-words_*)");
    cli.add_option("--jobs", jobs, "worker processes, one (voice, condition) at a time each (default 1)");
    cli.add_option("--grammar", grammar, "JSGF grammar");
    cli.add_option("--extra-dictionary", extra, "extra pronunciations");
    cli.add_option("--confidence-offset", rc.confidence_offset, "nat/frame at confidence 0.5 (other features neutral)");
    cli.add_option("--confidence-scale", rc.confidence_scale, "nat/frame");
    cli.add_option("--weight-min-word", rc.weight_min_word, "logit per nat/frame of the lowest word score");
    cli.add_option("--weight-word-mean", rc.weight_word_mean, "logit per nat/frame of the mean word score");
    cli.add_option("--weight-filler", rc.weight_filler, "logit per unit of filler excess");
    cli.add_option("--weight-phones", rc.weight_phones, "logit per unit of phone ratio - 1");
    cli.add_option("--threshold", rc.confidence_threshold, "confidence at or above which an utterance is accepted");
    cli.add_option("--phone-beam", rc.phone_beam, "beam of the phone loop");
    cli.add_option("--topn", rc.topn, "Gaussians scored per mixture, both decoders (0: PocketSphinx's 4)");
    cli.add_option("--grammar-lw", rc.grammar_lw, "language weight of the grammar decoder (0: PocketSphinx's 6.5)");
    cli.add_option("--keyphrase", rc.keyphrase, "keyword spotting's phrase, e.g. stop (default off, as deployed)");
    cli.add_option("--keyphrase-threshold", rc.keyphrase_threshold,
                   "log10 score at which the keyphrase is heard (100: never, to record scores only)");
    cli.add_option("--release-db", g_vad.release_db, "VAD: dB above the noise floor that keep speech going");
    cli.add_option("--hangover", g_vad.hangover_s, "VAD: quiet time that ends an utterance, s");
    cli.add_option("--early-hangover", g_vad.early_hangover_s,
                   "VAD: quiet time that ends an utterance whose hypothesis is a final sentence, s (0: off)");
    cli.add_option("--early-min-words", g_vad.early_min_words, "VAD: fewest words of an early-ended sentence");
    cli.add_option("--early-parses", g_vad.early_parses, "VAD: parses that end early whatever their length (default stop)")
        ->delimiter(',');
    std::string voices_opt, conds_opt;
    size_t n_cmd_opt = 0, n_non_opt = 0;
    cli.add_option("--voices", voices_opt, "comma list, e.g. slt,rms,espeak:en-us (overrides the run's)");
    cli.add_option("--conditions", conds_opt, "comma list of clean, pink20, pink10, white20, white10");
    cli.add_option("--commands", n_cmd_opt, "command sentences per voice");
    cli.add_option("--non-commands", n_non_opt, "non-command sentences per voice");
    std::string save_records, load_records, fit_voices_opt, fit_features_opt;
    cli.add_option("--save-records", save_records, "write every utterance's features to this file");
    cli.add_option("--load-records", load_records,
                   "decode nothing: take the utterances of a --save-records file (rejection flags apply)")
        ->check(CLI::ExistingFile);
    cli.add_option("--fit-voices", fit_voices_opt,
                   "comma list: fit on the even sentences of these voices, test on the odd sentences of the others "
                   "(held out; default: the even/odd sentences of every voice, a sentence split)");
    cli.add_option("--fit-features", fit_features_opt,
                   "comma list of d, min_word, word_mean, filler, phones the fitted model may use (default: all)");
    CLI11_PARSE(cli, argc, argv);
    const auto list = [](const std::string& s) {
        std::vector<std::string> out;
        std::stringstream ss(s);
        for (std::string x; std::getline(ss, x, ',');) {
            out.push_back(x);
        }
        return out;
    };

    rc.grammar = grammar;
    rc.extra_dictionary = extra;

    // espeak:en-us+f3 (a female variant) came after the model was fitted on the other six.
    std::vector<std::string> voices = {"slt", "rms", "awb", "kal16", "espeak:en-us", "espeak:en-us+f3", "espeak:en"};
    std::vector<std::string> conds = {"clean", "pink20", "pink10", "white20", "white10"};
    size_t n_cmd = kCommands.size(), n_non = kNonCommands.size();
    if (quick) {
        voices = {"slt"};
        conds = {"clean", "pink20"};
        n_cmd = 8;
        n_non = 4;
    }
    if (!voices_opt.empty()) {
        voices = list(voices_opt);
    }
    if (!conds_opt.empty()) {
        conds = list(conds_opt);
    }
    n_cmd = n_cmd_opt > 0 ? std::min(n_cmd_opt, kCommands.size()) : n_cmd;
    n_non = n_non_opt > 0 ? std::min(n_non_opt, kNonCommands.size()) : n_non;
    std::vector<Task> tasks;
    for (const auto& voice : voices) {
        for (const auto& cond : conds) {
            tasks.push_back({voice, cond});
        }
    }
    if (!fit_features_opt.empty()) {
        g_fit_features = {true, false, false, false, false, false};
        for (const auto& name : list(fit_features_opt)) {
            const auto at = std::find_if(kFeatureNames.begin() + 1, kFeatureNames.end(),
                                         [&](const char* n) { return name == n; });
            if (at == kFeatureNames.end()) {
                std::fprintf(stderr, "pbi-bench-speech: --fit-features: unknown feature '%s'\n", name.c_str());
                return 2;
            }
            g_fit_features[static_cast<size_t>(at - kFeatureNames.begin())] = true;
        }
    }
    const auto wall0 = std::chrono::steady_clock::now();
    std::vector<Record> records;
    if (load_records.empty()) {
        records = run_tasks(rc, tasks, n_cmd, n_non, verbose, std::max(1, jobs));
    } else {
        std::ifstream in(load_records);
        try {
            records = parse_records(in);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "pbi-bench-speech: %s: %s\n", load_records.c_str(), e.what());
            return 2;
        }
        tasks.clear();
        // --voices and --conditions choose among the loaded records.
        std::erase_if(records, [&](const Record& r) {
            const std::string cond = r.table_key.substr(r.table_key.find('_') + 1);
            return std::find(voices.begin(), voices.end(), r.voice) == voices.end() ||
                   std::find(conds.begin(), conds.end(), cond) == conds.end();
        });
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (!save_records.empty()) {
        std::ofstream out(save_records);
        for (const auto& r : records) {
            serialize(out, r);
        }
        if (!out) {
            std::fprintf(stderr, "pbi-bench-speech: cannot write %s\n", save_records.c_str());
            return 2;
        }
    }
    // The configured model decides again from the features (the same decision as while
    // decoding; for loaded records it is the model of this run's flags).
    const auto fit_voices = list(fit_voices_opt);
    for (auto& r : records) {
        r.accepted.clear();
        for (const auto& [f, text] : r.utterances) {
            if (!text.empty() && confidence_of(rc, f) >= rc.confidence_threshold) {
                r.accepted += (r.accepted.empty() ? "" : " ") + text;
            }
        }
    }
    // The model fitted here. Default, the sentence split: fitted on the even sentences of
    // every voice, tested on the odd ones of the same voices (not held out: the voices were
    // in the fit). --fit-voices, held out: fitted on the even sentences of those voices,
    // tested on the odd sentences of the other voices, so that neither a test record's voice
    // nor its sentence was in the fit (odd sentences of the fit voices and even ones of the
    // others are in neither side).
    const bool by_voice = !fit_voices.empty();
    const auto is_fit_voice = [&](const Record& r) {
        return std::find(fit_voices.begin(), fit_voices.end(), r.voice) != fit_voices.end();
    };
    const auto in_fit = [&](const Record& r) { return even_sentence(r) && (!by_voice || is_fit_voice(r)); };
    const auto in_test = [&](const Record& r) { return !even_sentence(r) && (!by_voice || !is_fit_voice(r)); };
    const std::string fitted_name = by_voice ? "fitted_heldout" : "fitted_sentence_split";
    // The configured model's own fit is known (kConfiguredFitVoices) for RecognizerConfig's
    // weights; the --confidence-*/--weight-* flags make another model, fitted who knows where.
    const RecognizerConfig defaults;
    const bool configured_fit_known =
        rc.confidence_offset == defaults.confidence_offset && rc.confidence_scale == defaults.confidence_scale &&
        rc.weight_min_word == defaults.weight_min_word && rc.weight_word_mean == defaults.weight_word_mean &&
        rc.weight_filler == defaults.weight_filler && rc.weight_phones == defaults.weight_phones;

    std::map<std::string, Stats> table;  // "flite_clean", "espeak_pink20", ...
    for (const auto& r : records) {
        auto& s = table[r.table_key];
        s.audio_s += r.audio_s;
        s.cpu_s += r.cpu_s;
        if (!std::isnan(r.delay_ms)) {
            s.delays_ms.push_back(r.delay_ms);
        }
        if (in_test(r)) {
            ++s.test;
            s.configured[configured_sample(r, configured_fit_known)].add(r.command, !r.accepted.empty());
        }
        if (r.command) {
            ++s.commands;
            s.sentences_right += same_sentence(r.accepted, r.ref);
            s.false_rejects += r.accepted.empty();
            const auto ref = scored_words(r.ref);
            s.ref_words += ref.size();
            s.word_errors += edit_distance(ref, scored_words(r.decoded));
        } else {
            ++s.non_commands;
            s.false_accepts += !r.accepted.empty();
        }
    }

    // The rejection model fitted on the fit side: an utterance should be accepted when it
    // is a command recognised right, rejected otherwise (non-commands, and commands heard
    // wrong or cut in two).
    std::vector<std::array<double, kNumFeatures>> x;
    std::vector<int> y;
    for (const auto& r : records) {
        for (const auto& [f, text] : r.utterances) {
            if (in_fit(r) && !text.empty()) {
                x.push_back(feature_vector(f));
                y.push_back(r.command && same_sentence(text, r.ref) ? 1 : 0);
            }
        }
    }
    const auto n_right = static_cast<size_t>(std::count(y.begin(), y.end(), 1));
    const bool fitted = n_right > 0 && n_right < y.size();  // both classes, or fit_logistic gives 0s
    const auto b = fit_logistic(x, y);
    const auto fitted_accepts = [&](const Features& f, const std::string& text) {
        if (text.empty()) {
            return false;
        }
        double z = 0;
        const auto v = feature_vector(f);
        for (size_t k = 0; k < v.size(); ++k) {
            z += b[k] * v[k];
        }
        return logistic(z) >= 0.5;
    };
    for (const auto& r : records) {
        if (!fitted || !in_test(r)) {
            continue;
        }
        std::string accepted;
        for (const auto& [f, text] : r.utterances) {
            if (fitted_accepts(f, text)) {
                accepted += (accepted.empty() ? "" : " ") + text;
            }
        }
        auto& s = table[r.table_key];
        s.fitted.add(r.command, !accepted.empty());
        s.fit_right += r.command && same_sentence(accepted, r.ref);
    }
    const std::string fit_side =
        by_voice ? "the even sentences of " + fit_voices_opt : std::string("the even sentences of every voice");
    const std::string test_side = by_voice ? "the odd sentences of the voices other than " + fit_voices_opt
                                           : std::string("the odd sentences of every voice");
    if (fitted) {
        std::printf("rejection model fitted on %s (%zu utterances), in config form:\n", fit_side.c_str(), x.size());
        if (b[1] > 0) {
            std::printf("  confidence: {offset: %.4f, scale: %.4f, weight_min_word: %.4f, weight_word_mean: %.4f, "
                        "weight_filler: %.4f, weight_phones: %.4f, threshold: 0.5}\n",
                        -b[0] / b[1], 1.0 / b[1], b[2], b[3], b[4], b[5]);
        } else {
            std::printf("  (the fitted weight of d is not positive: %.4f; no config form)\n", b[1]);
        }
    } else {
        std::printf("no rejection model fitted: %s give %zu utterances, %zu of them commands heard right\n",
                    fit_side.c_str(), x.size(), n_right);
    }
    std::printf("configured: offset %.4f scale %.4f weight_min_word %.4f weight_word_mean %.4f weight_filler %.4f "
                "weight_phones %.4f threshold %.2f\n",
                rc.confidence_offset, rc.confidence_scale, rc.weight_min_word, rc.weight_word_mean, rc.weight_filler,
                rc.weight_phones, rc.confidence_threshold);
    if (!configured_fit_known) {
        std::printf("(the configured model is set by flags: the voices and sentences it was fitted on are not known "
                    "here, so every record counts as in-sample for it)\n");
    }

    // The real recording.
    {
        Recognizer rec(rc);
        const auto audio = read_audio_file("/usr/share/pocketsphinx/test/data/goforward.raw", AudioFormat::kRaw);
        const auto d = rec.decode(audio);
        std::printf("goforward.raw (\"go forward ten meters\"): heard '%s' parse %s confidence %.3f %s\n",
                    d.text.c_str(), d.parse.c_str(), d.confidence, d.accepted ? "accepted" : "rejected");
        std::printf("BENCH speech_goforward_prefix_correct %d bool\n", d.text == "go forward" && d.accepted ? 1 : 0);
    }
    std::printf("%zu tasks (voice x condition) in %d worker(s): %.0f s wall; VAD hangover %.2f s, early %.2f s "
                "(>= %d words), release %.1f dB\n",
                tasks.size(), std::max(1, jobs), wall_s, g_vad.hangover_s, g_vad.early_hangover_s, g_vad.early_min_words,
                g_vad.release_db);

    // The configured model's columns: the kinds of record the run has.
    std::array<bool, kNumSamples> present{};
    for (const auto& [name, s] : table) {
        for (size_t c = 0; c < kNumSamples; ++c) {
            present[c] = present[c] || s.configured[c].commands + s.configured[c].non_commands > 0;
        }
    }
    std::string fit_voice_list;
    for (const auto& v : kConfiguredFitVoices) {
        fit_voice_list += (fit_voice_list.empty() ? "" : ",") + v;
    }
    std::printf("\nconfigured model on every sentence (FR%%, FA%%; %s)\n",
                configured_fit_known ? ("in-sample on its fit voices " + fit_voice_list).c_str()
                                     : "its fit not known: in-sample");
    std::printf("test split (test): %s; on it\n", test_side.c_str());
    for (size_t c = 0; c < kNumSamples; ++c) {
        if (present[c]) {
            std::printf("  %s: the configured model, %s (%s_*)\n", kSampleColumns[c],
                        kSampleMeanings[c], kSampleNames[c]);
        }
    }
    std::printf("  fit: the model fitted here on %s (%s_*; %s)\n", fit_side.c_str(), fitted_name.c_str(),
                by_voice ? "held out: neither voice nor sentence in the fit"
                         : "sentence split: the same voices, so not held out");
    std::printf("%-16s %5s %6s %6s %6s %6s %6s %6s %7s | %4s", "condition", "cmds", "sent%", "word%", "FR%", "FA%",
                "RTF", "dly50", "dly90", "test");
    for (size_t c = 0; c < kNumSamples; ++c) {
        if (present[c]) {
            const std::string col = kSampleColumns[c];
            std::printf(" %6s %6s", (col + "FR%").c_str(), (col + "FA%").c_str());
        }
    }
    std::printf(" | %6s %6s\n", "fitFR%", "fitFA%");
    // A percentage of n records, "-" of none.
    const auto pct = [](int n, double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.1f", v);
        return n > 0 ? std::string(buf) : std::string("-");
    };
    const auto cell = [&](int n, double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%6s", pct(n, v).c_str());
        return std::string(buf);
    };
    std::array<Counts, kNumSamples> all;
    Counts all_fitted;
    std::string lines;
    for (const auto& [name, s] : table) {
        const double sent = 100.0 * s.sentences_right / std::max(1, s.commands);
        const double word = 100.0 * (1.0 - static_cast<double>(s.word_errors) / std::max<size_t>(1, s.ref_words));
        const double fr = 100.0 * s.false_rejects / std::max(1, s.commands);
        const double fa = 100.0 * s.false_accepts / std::max(1, s.non_commands);
        const double rtf = s.cpu_s / s.audio_s;
        const double d50 = percentile(s.delays_ms, 0.5), d90 = percentile(s.delays_ms, 0.9);
        std::printf("%-16s %5d %6.1f %6.1f %6.1f %6.1f %6.3f %6.0f %7.0f | %4d", name.c_str(), s.commands, sent, word,
                    fr, fa, rtf, d50, d90, s.test);
        for (size_t c = 0; c < kNumSamples; ++c) {
            const auto& k = s.configured[c];
            all[c] += k;
            if (present[c]) {
                std::printf(" %s %s", cell(k.commands, k.fr()).c_str(), cell(k.non_commands, k.fa()).c_str());
            }
        }
        all_fitted += s.fitted;
        std::printf(" | %s %s\n", cell(s.fitted.commands, s.fitted.fr()).c_str(),
                    cell(s.fitted.non_commands, s.fitted.fa()).c_str());
        const auto bench = [&](const std::string& figure, double value, const char* unit, const char* fmt) {
            char v[64];
            std::snprintf(v, sizeof v, fmt, value);
            lines += "BENCH speech_" + name + "_" + figure + " " + v + " " + unit + "\n";
        };
        // A rejection figure is printed only when it has records to count.
        const auto bench_rejection = [&](const std::string& prefix, const Counts& k) {
            if (k.commands > 0) {
                bench(prefix + "_false_reject", k.fr(), "%", "%.1f");
            }
            if (k.non_commands > 0) {
                bench(prefix + "_false_accept", k.fa(), "%", "%.1f");
            }
        };
        bench("sentence_accuracy", sent, "%", "%.1f");
        bench("word_accuracy", word, "%", "%.1f");
        bench("false_reject", fr, "%", "%.1f");
        bench("false_accept", fa, "%", "%.1f");
        for (size_t c = 0; c < kNumSamples; ++c) {
            bench_rejection(kSampleNames[c], s.configured[c]);
        }
        bench_rejection(fitted_name, s.fitted);
        bench("rtf", rtf, "x", "%.3f");
        bench("delay_median", d50, "ms", "%.0f");
        bench("delay_p90", d90, "ms", "%.0f");
    }
    std::string point;
    for (size_t c = 0; c < kNumSamples; ++c) {
        const auto& k = all[c];
        if (k.commands + k.non_commands > 0) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "%s%s FR %.1f %% FA %.1f %%", point.empty() ? "" : ", ",
                          kSampleNames[c], k.fr(), k.fa());
            point += buf;
        }
    }
    std::string fitted_point = fitted_name + " (no records)";
    if (!fitted) {
        fitted_point = "no model fitted";
    } else if (all_fitted.commands + all_fitted.non_commands > 0) {
        fitted_point = fitted_name + " FR " + pct(all_fitted.commands, all_fitted.fr()) + " % FA " +
                       pct(all_fitted.non_commands, all_fitted.fa()) + " %";
    }
    std::printf("operating point, test split, all conditions: configured %s; %s\n\n",
                point.empty() ? "(no records)" : point.c_str(), fitted_point.c_str());
    std::fputs(lines.c_str(), stdout);
    // The overall configured figures (the last lines; the smoke test expects
    // speech_insample_false_accept of the quick run last).
    for (size_t c = 0; c < kNumSamples; ++c) {
        const auto& k = all[c];
        if (k.commands > 0) {
            std::printf("BENCH speech_%s_false_reject %.1f %%\n", kSampleNames[c], k.fr());
        }
        if (k.non_commands > 0) {
            std::printf("BENCH speech_%s_false_accept %.1f %%\n", kSampleNames[c], k.fa());
        }
    }
    return 0;
}
