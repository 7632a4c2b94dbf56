#!/usr/bin/env python3
"""Instructions per mechanical step of the co-simulation's two paths, counted by callgrind (issue 17).

The wall-clock speed-ups of bench/dmc_bench_cosim move with this shared VM by tens of per cent from run to
run; an instruction count does not. This runs the same benchmarks -- each scenario on the default
(analytic) path and on the previous (mesh) path, the same settle, edits and log -- under
`valgrind --tool=callgrind`, collecting only inside the bench's timed steps (its `timedStep`), and divides
the instructions by the number of those steps (callgrind's call count of `timedStep`). A ratio of counts is
not a ratio of times (a cache miss costs more than an add), so it stands beside the timed speed-up, not in
its place.

usage: step_instructions.py BENCH OUT.json [--work DIR] [--steps N]
  BENCH  build/release/bench/dmc_bench_cosim
Writes {"format": 1, "runs": {"sitting/analytic": {"instructions", "steps", "per_step"}, ...}}. Exits 2 on
bad input or when a run or its count fails.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

RUNS = ["%s/%s" % (sc, path) for sc in ("sitting", "sitting_torque") for path in ("analytic", "mesh")]
TIMED = "timedStep"  # bench/bench_cosim.cpp: the function around each timed step


class BadInput(Exception):
    pass


def count(out_file):
    """(instructions collected, calls of the timed step) from a callgrind output file."""
    total, calls, names, pending = None, 0, {}, False
    with open(out_file) as f:
        for line in f:
            m = re.match(r"^cfn=\((\d+)\)(?: (.*))?$", line)
            if m:
                if m.group(2):
                    names[m.group(1)] = m.group(2)
                pending = TIMED in names.get(m.group(1), "")
                continue
            if pending and line.startswith("calls="):
                calls += int(line.split()[0][len("calls="):])
                pending = False
                continue
            m = re.match(r"^fn=\((\d+)\) (.*)$", line)
            if m:
                names[m.group(1)] = m.group(2)
            m = re.match(r"^totals: (\d+)", line)
            if m:
                total = int(m.group(1))
    if total is None or calls == 0:
        raise BadInput("%s: no totals or no call of %s (callgrind output of another binary?)" % (out_file, TIMED))
    return total, calls


def measure(bench, run, work, steps):
    out = os.path.join(work, run.replace("/", "_") + ".callgrind")
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, "--toggle-collect=*%s*" % TIMED, bench,
           "--benchmark_filter=^CosimStep/%s/" % run, "--timed_steps=%d" % steps]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if p.returncode != 0:
        raise BadInput("%s: exit status %d\n%s" % (" ".join(cmd), p.returncode, p.stdout[-2000:]))
    if "ERROR OCCURRED" in p.stdout:
        raise BadInput("%s: the benchmark reported an error\n%s" % (run, p.stdout[-2000:]))
    total, calls = count(out)
    if calls != steps:
        raise BadInput("%s: %d timed steps counted, %d asked for" % (run, calls, steps))
    return {"instructions": total, "steps": calls, "per_step": total / calls}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bench")
    ap.add_argument("out")
    ap.add_argument("--work", help="folder for callgrind's files (default: a temporary one)")
    ap.add_argument("--steps", type=int, default=400,
                    help="timed steps a run, after the bench's 0.5 s settle (default 400: 0.2 s, 100 frames)")
    a = ap.parse_args()
    try:
        if not os.access(a.bench, os.X_OK):
            raise BadInput("%s: not an executable" % a.bench)
        if a.steps <= 0:
            raise BadInput("--steps must be > 0")
        runs = {}
        with tempfile.TemporaryDirectory(prefix="dmc_step_insn_") as tmp:  # callgrind's files: tens of MB
            work = a.work or tmp
            os.makedirs(work, exist_ok=True)
            for run in RUNS:
                runs[run] = measure(a.bench, run, work, a.steps)
                print("%-24s %9.0f instructions a step over %d timed steps" % (run, runs[run]["per_step"], runs[run]["steps"]),
                      flush=True)
        with open(a.out, "w") as f:
            json.dump({"format": 1, "runs": runs}, f, indent=1)
            f.write("\n")
    except (BadInput, OSError) as e:
        print("step_instructions.py: error: %s" % e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
