#!/usr/bin/env python3
"""What a lower acceptance threshold for "stop" alone would buy (issue 30), from the records
of a pbi-bench-speech run:

    pbi-bench-speech --commands 2 --non-commands 16 --save-records stop.txt --jobs 2
    tests/bench/speech/stop_report.py stop.txt [deploy/speech.yaml's confidence, as flags]

(--commands 2 decodes "stop" and "turn" of every voice and condition.) For each threshold
it prints how many spoken stops had an utterance decoded as a stop sentence ([address]
stop) at or above it, per condition, and how many non-command sentences had one (false
stops, and per 10 minutes of their audio). The confidence is computed here from the recorded features with the logistic of
common/speech/include/speech/recognizer.hpp, independently of the bench's own code.

Keyword spotting: with records made with `--keyphrase stop --keyphrase-threshold 100` (the
search's scores recorded, never acted on), `--keyphrase-thresholds K,...` adds a table of
what a stop heard at a score >= K would buy and cost (and commands it would take for stops).
`--voices` and `--non-commands a:b` choose records, so that a threshold is chosen on some
voices and sentences and judged on the others (held out).
"""
import argparse
import collections
import math

ADDRESSES = {"yellow robot", "green robot", "black robot", "cye", "robot"}


def is_stop(text):
    words = text.split()
    return bool(words) and words[-1] == "stop" and (len(words) == 1 or " ".join(words[:-1]) in ADDRESSES)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("records")
    ap.add_argument("--offset", type=float, default=-1.6946)
    ap.add_argument("--scale", type=float, default=0.8086)
    ap.add_argument("--weight-min-word", type=float, default=0.6308)
    ap.add_argument("--weight-word-mean", type=float, default=0.3283)
    ap.add_argument("--weight-filler", type=float, default=-5.5972)
    ap.add_argument("--weight-phones", type=float, default=-0.9099)
    ap.add_argument("--thresholds", default="0.42,0.3,0.2,0.1,0")
    ap.add_argument("--threshold", type=float, default=0.42, help="the rejection model's, for the keyphrase table")
    ap.add_argument("--keyphrase-thresholds", default="",
                    help="log10 keyphrase scores to try (records made with --keyphrase-threshold 100)")
    ap.add_argument("--voices", default="", help="comma list: only these voices' records")
    ap.add_argument("--non-commands", default="",
                    help="a:b: only the non-command sentences a..b-1 of each voice and condition, in list order")
    a = ap.parse_args()
    only = set(a.voices.split(",")) if a.voices else None

    def confidence(d, min_word, word_mean, filler, phones):
        z = ((d - a.offset) / a.scale + a.weight_min_word * min_word + a.weight_word_mean * word_mean
             + a.weight_filler * filler + a.weight_phones * (phones - 1))
        return 1 / (1 + math.exp(-z))

    records = []
    with open(a.records) as f:
        for n, line in enumerate(f, 1):
            p = line.rstrip("\n").split("\t")
            if p[0] == "R":
                records.append({"voice": p[1], "cond": p[2].split("_")[-1], "ref": p[3], "command": p[4] == "1",
                                "audio_s": float(p[6]), "utts": [], "keyphrase": -1000.0})
            elif p[0] == "U":
                if not records or len(p) < 8:
                    raise SystemExit(f"{a.records}:{n}: expected an R line first and 8 fields, got {len(p)}")
                records[-1]["utts"].append((confidence(*map(float, p[1:6])), p[7]))
                if len(p) > 8:
                    records[-1]["keyphrase"] = max(records[-1]["keyphrase"], float(p[8]))
    if only:
        records = [r for r in records if r["voice"] in only]
    if a.non_commands:
        first, last = map(int, a.non_commands.split(":"))
        seen = collections.Counter()
        kept = []
        for r in records:
            if not r["command"]:
                k = seen[(r["voice"], r["cond"])]
                seen[(r["voice"], r["cond"])] += 1
                if not first <= k < last:
                    continue
            kept.append(r)
        records = kept
    stops = [r for r in records if r["command"] and is_stop(r["ref"])]
    others = [r for r in records if not r["command"]]
    conds = sorted({r["cond"] for r in stops})
    minutes = sum(r["audio_s"] for r in others) / 60
    print(f"{len(stops)} spoken stops, {len(others)} non-command sentences ({minutes:.1f} min of audio)")
    print("threshold  " + "  ".join(f"{c:>8}" for c in conds) + "   false stops (per 10 min)")
    for t in map(float, a.thresholds.split(",")):
        heard = lambda r: any(is_stop(text) and c >= t for c, text in r["utts"])
        per = collections.Counter(r["cond"] for r in stops if heard(r))
        total = collections.Counter(r["cond"] for r in stops)
        cells = "  ".join(f"{per[c]:>3}/{total[c]:<4}" for c in conds)
        false_stops = sum(1 for r in others if heard(r))
        print(f"{t:9.2f}  {cells}   {false_stops}/{len(others)} ({10 * false_stops / minutes:.1f})")
    if a.keyphrase_thresholds:
        # A record is a stop when the grammar's stop is accepted or the keyphrase scored at
        # or above K (recognizer.hpp); a command other than stop that scores so is lost.
        commands = [r for r in records if r["command"] and not is_stop(r["ref"])]
        print(f"keyphrase (rejection threshold {a.threshold}; {len(commands)} other commands)")
        print("        K  " + "  ".join(f"{c:>8}" for c in conds) + "   false stops (per 10 min)   commands lost")
        for k in map(float, a.keyphrase_thresholds.split(",")):
            heard = lambda r: r["keyphrase"] >= k or any(is_stop(text) and c >= a.threshold for c, text in r["utts"])
            per = collections.Counter(r["cond"] for r in stops if heard(r))
            total = collections.Counter(r["cond"] for r in stops)
            cells = "  ".join(f"{per[c]:>3}/{total[c]:<4}" for c in conds)
            false_stops = sum(1 for r in others if heard(r))
            lost = sum(1 for r in commands if r["keyphrase"] >= k)
            print(f"{k:9.1f}  {cells}   {false_stops}/{len(others)} ({10 * false_stops / minutes:.1f})"
                  f"   {lost}/{len(commands)}")
        print("keyphrase scores of the spoken stops:")
        for r in stops:
            print(f"  {r['voice']} {r['cond']}: {r['keyphrase']:.1f}")
        print("best keyphrase scores of the non-command sentences:")
        for r in sorted(others, key=lambda r: -r["keyphrase"])[:12]:
            print(f"  {r['voice']} {r['cond']} {r['ref']!r}: {r['keyphrase']:.1f}")
    print("spoken stops never decoded as a stop sentence:")
    for r in stops:
        if not any(is_stop(text) for _, text in r["utts"]):
            print(f"  {r['voice']} {r['cond']}: {' | '.join(text for _, text in r['utts']) or '(nothing)'}")


if __name__ == "__main__":
    main()
