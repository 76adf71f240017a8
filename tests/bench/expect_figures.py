#!/usr/bin/env python3
"""Runs a benchmark and checks the figures that are not timings against their targets.

    expect_figures.py NAME>=VALUE [NAME<=VALUE ...] -- BENCH_COMMAND [ARGS ...]

The command's output passes through unchanged. Every `BENCH <name> <value> <unit>` line
is collected; the run fails (exit 1) when the command fails, a named figure is missing or
not a number, or a figure misses its target, with one line per figure saying which.
Timings are never given here: they are printed by the benchmarks, not asserted.
"""
import re
import subprocess
import sys


def main(argv):
    if "--" not in argv:
        print("usage: expect_figures.py NAME>=VALUE ... -- COMMAND ...", file=sys.stderr)
        return 2
    split = argv.index("--")
    checks = []
    for spec in argv[:split]:
        m = re.fullmatch(r"([A-Za-z0-9_]+)(>=|<=|==)(-?[0-9.]+)", spec)
        if not m:
            print(f"expect_figures: bad check '{spec}' (NAME>=VALUE, NAME<=VALUE or NAME==VALUE)", file=sys.stderr)
            return 2
        checks.append((m.group(1), m.group(2), float(m.group(3))))
    command = argv[split + 1:]
    figures = {}
    with subprocess.Popen(command, stdout=subprocess.PIPE, text=True) as proc:
        for line in proc.stdout:
            sys.stdout.write(line)
            m = re.match(r"BENCH (\S+) (\S+) ?(.*)", line)
            if m:
                figures[m.group(1)] = (m.group(2), m.group(3).strip())
    sys.stdout.flush()
    failed = proc.returncode != 0
    if failed:
        print(f"expect_figures: {command[0]} exited with {proc.returncode}")
    for name, op, target in checks:
        if name not in figures:
            print(f"expect_figures: {name}: missing (no 'BENCH {name}' line)")
            failed = True
            continue
        text, unit = figures[name]
        try:
            value = float(text)
        except ValueError:
            print(f"expect_figures: {name}: '{text}' is not a number")
            failed = True
            continue
        ok = value >= target if op == ">=" else value <= target if op == "<=" else value == target
        print(f"expect_figures: {name} = {text} {unit}, target {op} {target:g}: {'ok' if ok else 'MISSED'}")
        failed = failed or not ok
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
