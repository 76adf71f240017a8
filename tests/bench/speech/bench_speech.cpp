// pbi-bench-speech: recognition accuracy, rejection, real-time factor and delay of the
// speech pipeline (EnergyVad + Recognizer, as pbi-speech runs it) on a corpus made here:
// command sentences of the grammar and non-command sentences, rendered by flite voices
// (slt, rms, awb, kal16) and espeak-ng voices, clean and with white or pink noise mixed
// in at 20 and 10 dB SNR (seeded generator; SNR against the power of the loud frames),
// plus the real recording goforward.raw. Each utterance is streamed in 20 ms chunks
// between 0.5 s and 1.0 s of (noisy) silence.
//
// Per condition: sentence accuracy (accepted text == reference), word accuracy of the
// decoded words (1 - (S+D+I)/N, Levenshtein), false-reject rate of commands, false-accept
// rate of non-commands, real-time factor (decode CPU / audio), and delay from the true end
// of speech to the event (audio time until the VAD closes plus the compute of that push),
// median and p90.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

#include <CLI/CLI.hpp>

#include "speech/audio.hpp"
#include "speech/recognizer.hpp"
#include "speech/stream.hpp"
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

double power_of_loud(const std::vector<int16_t>& s)
{
    double sum = 0;
    size_t n = 0;
    for (size_t f = 0; f + 160 <= s.size(); f += 160) {
        double e = 0;
        for (size_t i = f; i < f + 160; ++i) {
            e += static_cast<double>(s[i]) * s[i];
        }
        if (10 * std::log10(e / 160 + 1) > 40) {
            sum += e;
            n += 160;
        }
    }
    return n ? sum / static_cast<double>(n) : 1.0;
}

// White or pink (Paul Kellet's filter) noise at `snr_db` below `speech_power`.
std::vector<double> noise(size_t n, bool pink, double speech_power, double snr_db, std::mt19937& rng)
{
    std::normal_distribution<double> g(0, 1);
    std::vector<double> x(n);
    double b0 = 0, b1 = 0, b2 = 0, b3 = 0, b4 = 0, b5 = 0, b6 = 0;
    for (auto& v : x) {
        const double w = g(rng);
        if (!pink) {
            v = w;
            continue;
        }
        b0 = 0.99886 * b0 + w * 0.0555179;
        b1 = 0.99332 * b1 + w * 0.0750759;
        b2 = 0.96900 * b2 + w * 0.1538520;
        b3 = 0.86650 * b3 + w * 0.3104856;
        b4 = 0.55000 * b4 + w * 0.5329522;
        b5 = -0.7616 * b5 - w * 0.0168980;
        v = b0 + b1 + b2 + b3 + b4 + b5 + b6 + w * 0.5362;
        b6 = w * 0.115926;
    }
    double p = 0;
    for (double v : x) {
        p += v * v;
    }
    p /= static_cast<double>(n);
    const double k = std::sqrt(speech_power / std::pow(10.0, snr_db / 10) / p);
    for (auto& v : x) {
        v *= k;
    }
    return x;
}

struct Item {
    std::string ref;
    bool command;
    std::vector<int16_t> clean;  // trimmed to its loud span
};

struct Stats {
    int commands = 0, sentences_right = 0, false_rejects = 0;
    int non_commands = 0, false_accepts = 0;
    size_t ref_words = 0, word_errors = 0;
    double audio_s = 0, cpu_s = 0;
    std::vector<double> delays_ms;
    std::vector<double> d_cmd, d_non;
};

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) {
        return NAN;
    }
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size())))];
}

void run_item(Recognizer& rec, const Item& item, const std::string& cond, std::mt19937& rng, Stats& st, bool verbose)
{
    const std::vector<int16_t> lead(8000, 0), tail(16000, 0);
    std::vector<double> sig;
    for (const std::vector<int16_t>* part : {&lead, &item.clean, &tail}) {
        for (int16_t v : *part) {
            sig.push_back(v);
        }
    }
    const size_t speech_end = lead.size() + item.clean.size();
    if (cond != "clean") {
        const bool pink = cond.rfind("pink", 0) == 0;
        const double snr = std::stod(cond.substr(pink ? 4 : 5));
        const auto nz = noise(sig.size(), pink, power_of_loud(item.clean), snr, rng);
        for (size_t i = 0; i < sig.size(); ++i) {
            sig[i] += nz[i];
        }
    }
    std::vector<int16_t> audio(sig.size());
    for (size_t i = 0; i < sig.size(); ++i) {
        audio[i] = static_cast<int16_t>(std::clamp(std::lround(sig[i]), -32768L, 32767L));
    }
    StreamRecognizer stream(rec, VadConfig{});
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
                    st.delays_ms.push_back(audio_delay + dt * 1000);
                }
                finals.push_back(std::move(u));
            }
        }
    }
    for (auto& u : stream.finish()) {
        finals.push_back(std::move(u));
    }
    st.audio_s += static_cast<double>(audio.size()) / 16000;
    st.cpu_s += cpu;
    std::string accepted, decoded;
    double dmax = -1e9;
    for (const auto& u : finals) {
        decoded += (decoded.empty() ? "" : " ") + u.text;
        if (u.accepted) {
            accepted += (accepted.empty() ? "" : " ") + u.text;
        }
        dmax = std::max(dmax, u.score_per_frame);
    }
    if (item.command) {
        ++st.commands;
        st.sentences_right += accepted == item.ref;
        st.false_rejects += accepted.empty();
        const auto ref = split(item.ref);
        st.ref_words += ref.size();
        st.word_errors += edit_distance(ref, split(decoded));
        st.d_cmd.push_back(dmax);
    } else {
        ++st.non_commands;
        st.false_accepts += !accepted.empty();
        st.d_non.push_back(dmax);
    }
    if (verbose) {
        std::printf("  %-6s %-9s %-34s -> %-30s %s d=%.2f\n", item.command ? "cmd" : "non", cond.c_str(),
                    item.ref.c_str(), decoded.c_str(), accepted.empty() ? "rejected" : "accepted", dmax);
    }
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App cli{"pbi-bench-speech: accuracy, rejection, real-time factor and delay of pbi-speech's recogniser"};
    bool quick = false, verbose = false;
    std::string grammar = std::string(PBI_SOURCE_DIR) + "/deploy/speech/commands.gram";
    std::string extra = std::string(PBI_SOURCE_DIR) + "/deploy/speech/extra.dict";
    double offset = RecognizerConfig{}.confidence_offset;
    cli.add_flag("--quick", quick, "two flite voices, 12 commands, 5 non-commands, clean and pink 20 dB");
    cli.add_flag("--verbose", verbose, "one line per utterance");
    cli.add_option("--grammar", grammar, "JSGF grammar");
    cli.add_option("--extra-dictionary", extra, "extra pronunciations");
    cli.add_option("--confidence-offset", offset, "nat/frame at confidence 0.5");
    double phone_beam = RecognizerConfig{}.phone_beam;
    cli.add_option("--phone-beam", phone_beam, "beam of the phone loop");
    std::string voices_opt, conds_opt;
    size_t n_cmd_opt = 0, n_non_opt = 0;
    cli.add_option("--voices", voices_opt, "comma list, e.g. slt,rms,espeak:en-us (overrides the run's)");
    cli.add_option("--conditions", conds_opt, "comma list of clean, pink20, pink10, white20, white10");
    cli.add_option("--commands", n_cmd_opt, "command sentences per voice");
    cli.add_option("--non-commands", n_non_opt, "non-command sentences per voice");
    CLI11_PARSE(cli, argc, argv);
    const auto list = [](const std::string& s) {
        std::vector<std::string> out;
        std::stringstream ss(s);
        for (std::string x; std::getline(ss, x, ',');) {
            out.push_back(x);
        }
        return out;
    };

    RecognizerConfig rc;
    rc.grammar = grammar;
    rc.extra_dictionary = extra;
    rc.confidence_offset = offset;
    rc.phone_beam = phone_beam;
    Recognizer rec(rc);

    std::vector<std::string> voices = {"slt", "rms", "awb", "kal16", "espeak:en-us", "espeak:en"};
    std::vector<std::string> conds = {"clean", "pink20", "pink10", "white20", "white10"};
    size_t n_cmd = kCommands.size(), n_non = kNonCommands.size();
    if (quick) {
        voices = {"slt", "rms"};
        conds = {"clean", "pink20"};
        n_cmd = 12;
        n_non = 5;
    }
    if (!voices_opt.empty()) {
        voices = list(voices_opt);
    }
    if (!conds_opt.empty()) {
        conds = list(conds_opt);
    }
    n_cmd = n_cmd_opt > 0 ? std::min(n_cmd_opt, kCommands.size()) : n_cmd;
    n_non = n_non_opt > 0 ? std::min(n_non_opt, kNonCommands.size()) : n_non;
    std::mt19937 rng(20261213);
    std::map<std::string, Stats> table;  // "flite/clean", "espeak/pink20", ...
    for (const auto& voice : voices) {
        std::vector<Item> items;
        for (size_t i = 0; i < n_cmd; ++i) {
            items.push_back({kCommands[i * kCommands.size() / n_cmd], true, {}});
        }
        for (size_t i = 0; i < n_non; ++i) {
            items.push_back({kNonCommands[i], false, {}});
        }
        for (auto& it : items) {
            const auto s = testing::synthesize(it.ref, voice);
            const auto [a, b] = testing::loud_span(s, 30.0);
            it.clean.assign(s.begin() + static_cast<std::ptrdiff_t>(a), s.begin() + static_cast<std::ptrdiff_t>(b));
        }
        const std::string family = voice.rfind("espeak:", 0) == 0 ? "espeak" : "flite";
        for (const auto& cond : conds) {
            Stats voice_stats;
            for (const auto& it : items) {
                run_item(rec, it, cond, rng, voice_stats, verbose);
            }
            auto& s = table[family + "_" + cond];
            s.commands += voice_stats.commands;
            s.sentences_right += voice_stats.sentences_right;
            s.false_rejects += voice_stats.false_rejects;
            s.non_commands += voice_stats.non_commands;
            s.false_accepts += voice_stats.false_accepts;
            s.ref_words += voice_stats.ref_words;
            s.word_errors += voice_stats.word_errors;
            s.audio_s += voice_stats.audio_s;
            s.cpu_s += voice_stats.cpu_s;
            s.delays_ms.insert(s.delays_ms.end(), voice_stats.delays_ms.begin(), voice_stats.delays_ms.end());
            s.d_cmd.insert(s.d_cmd.end(), voice_stats.d_cmd.begin(), voice_stats.d_cmd.end());
            s.d_non.insert(s.d_non.end(), voice_stats.d_non.begin(), voice_stats.d_non.end());
            std::fprintf(stderr, "done voice=%s cond=%s\n", voice.c_str(), cond.c_str());
        }
    }
    // The real recording.
    {
        const auto audio = read_audio_file("/usr/share/pocketsphinx/test/data/goforward.raw", AudioFormat::kRaw);
        const auto d = rec.decode(audio);
        std::printf("goforward.raw (\"go forward ten meters\"): heard '%s' parse %s confidence %.3f %s\n",
                    d.text.c_str(), d.parse.c_str(), d.confidence, d.accepted ? "accepted" : "rejected");
        std::printf("BENCH speech_goforward_prefix_correct %d bool\n", d.text == "go forward" && d.accepted ? 1 : 0);
    }
    std::printf("\n%-16s %6s %8s %8s %8s %8s %6s %9s %9s  %s\n", "condition", "cmds", "sent%", "word%", "FR%",
                "FA%", "RTF", "delay50", "delay90", "d cmd p10 / non p90");
    for (const auto& [name, s] : table) {
        const double sent = 100.0 * s.sentences_right / std::max(1, s.commands);
        const double word = 100.0 * (1.0 - static_cast<double>(s.word_errors) / std::max<size_t>(1, s.ref_words));
        const double fr = 100.0 * s.false_rejects / std::max(1, s.commands);
        const double fa = 100.0 * s.false_accepts / std::max(1, s.non_commands);
        const double rtf = s.cpu_s / s.audio_s;
        const double d50 = percentile(s.delays_ms, 0.5), d90 = percentile(s.delays_ms, 0.9);
        std::printf("%-16s %6d %8.1f %8.1f %8.1f %8.1f %6.3f %9.0f %9.0f  %.2f / %.2f\n", name.c_str(), s.commands,
                    sent, word, fr, fa, rtf, d50, d90, percentile(s.d_cmd, 0.1), percentile(s.d_non, 0.9));
        std::printf("BENCH speech_%s_sentence_accuracy %.1f %%\n", name.c_str(), sent);
        std::printf("BENCH speech_%s_word_accuracy %.1f %%\n", name.c_str(), word);
        std::printf("BENCH speech_%s_false_reject %.1f %%\n", name.c_str(), fr);
        std::printf("BENCH speech_%s_false_accept %.1f %%\n", name.c_str(), fa);
        std::printf("BENCH speech_%s_rtf %.3f x\n", name.c_str(), rtf);
        std::printf("BENCH speech_%s_delay_median %.0f ms\n", name.c_str(), d50);
        std::printf("BENCH speech_%s_delay_p90 %.0f ms\n", name.c_str(), d90);
    }
    return 0;
}
