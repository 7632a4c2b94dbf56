#!/usr/bin/env python3
"""The planner's figures.

  methods.py convergence PLAN_DIR OUT.png
      One search's convergence (PLAN_DIR/convergence.csv): every evaluation's fitness and the best so far,
      per stage.
  methods.py compare DMC_PLAN PLANNING_FILE OUT_DIR [--methods isres,crs2,esch] [--seeds 1,2]
                     [--evaluations N] [--population P] [--workers W]
      The same planning problem searched by each global method from each seed (no local stage, no
      verification), then OUT_DIR/methods.png and methods.json: the best fitness against evaluations,
      averaged over the seeds (and each seed's curve, thin). Runs already in OUT_DIR are kept (their
      journals are resumed), so an interrupted comparison continues.

Uses Debian's python3-matplotlib (run with /usr/bin/python3).
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys


def read_convergence(path):
    rows = list(csv.DictReader(open(path)))
    if not rows:
        sys.exit("methods.py: %s: no evaluations" % path)
    return ([int(r["evaluation"]) for r in rows], [r["stage"] for r in rows],
            [float(r["fitness"]) for r in rows], [float(r["best_fitness"]) for r in rows])


def convergence(args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ev, stage, f, best = read_convergence(os.path.join(args.plan_dir, "convergence.csv"))
    fig, ax = plt.subplots(figsize=(7, 4))
    for s in dict.fromkeys(stage):
        idx = [i for i, x in enumerate(stage) if x == s]
        ax.scatter([ev[i] for i in idx], [f[i] for i in idx], s=6, alpha=0.5, label="%s: each candidate" % s)
    ax.plot(ev, best, color="k", lw=1.5, label="best so far")
    ax.set_yscale("log")
    ax.set_xlabel("evaluation (co-simulation of one candidate)")
    ax.set_ylabel("fitness")
    ax.set_title("dmc-plan: %s" % os.path.basename(os.path.normpath(args.plan_dir)))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print("methods.py: wrote", args.out)


def variant(planning, algorithm, seed, evaluations, population):
    """The planning file's text with one global stage and the seed; relative paths made absolute."""
    base = os.path.dirname(os.path.abspath(planning))
    text = open(planning).read()
    for key in ("scenario", "motion"):
        m = re.search(r"^%s:\s*(\S+)" % key, text, re.M)
        if not m:
            sys.exit("methods.py: %s: no %s: line" % (planning, key))
        text = text[:m.start(1)] + os.path.normpath(os.path.join(base, m.group(1))) + text[m.end(1):]
    m = re.search(r"^search:\n(?:[ #].*\n?)*", text, re.M)
    if not m:
        sys.exit("methods.py: %s: no search: section" % planning)
    search = ("search:\n  seed: %d\n  stages:\n    - {algorithm: %s, evaluations: %d, population: %d}\n"
              % (seed, algorithm, evaluations, population))
    return text[:m.start()] + search + text[m.end():]


def compare(args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    methods = args.methods.split(",")
    seeds = [int(s) for s in args.seeds.split(",")]
    os.makedirs(args.out_dir, exist_ok=True)
    curves = {}
    for method in methods:
        for seed in seeds:
            name = "%s_seed%d" % (method, seed)
            planning = os.path.join(args.out_dir, name + ".yaml")
            run = os.path.join(args.out_dir, name)
            text = variant(args.planning, method, seed, args.evaluations, args.population)
            if not os.path.exists(os.path.join(run, "convergence.csv")):
                if os.path.exists(os.path.join(run, "journal.txt")):
                    cmd = [args.dmc_plan, "--resume", run]
                else:
                    open(planning, "w").write(text)
                    cmd = [args.dmc_plan, planning, "--out", run]
                cmd += ["--no-verify", "--workers", str(args.workers)]
                print("methods.py:", " ".join(cmd), flush=True)
                subprocess.run(cmd, check=True)
            curves[(method, seed)] = read_convergence(os.path.join(run, "convergence.csv"))[3]
    fig, ax = plt.subplots(figsize=(7, 4))
    summary = {"planning": args.planning, "evaluations": args.evaluations, "population": args.population,
               "seeds": seeds, "methods": {}}
    for k, method in enumerate(methods):
        color = "C%d" % k
        runs = [curves[(method, s)] for s in seeds]
        n = min(len(r) for r in runs)
        mean = [sum(r[i] for r in runs) / len(runs) for i in range(n)]
        for r in runs:
            ax.plot(range(1, len(r) + 1), r, color=color, lw=0.6, alpha=0.4)
        ax.plot(range(1, n + 1), mean, color=color, lw=2, label="%s (mean of %d seeds)" % (method.upper(), len(seeds)))
        summary["methods"][method] = {"final_best_mean": mean[-1], "final_best_per_seed": [r[-1] for r in runs],
                                      "best_mean_at": {str(e): mean[e - 1] for e in (n // 4, n // 2, n) if e >= 1}}
    ax.set_yscale("log")
    ax.set_xlabel("evaluations (co-simulations)")
    ax.set_ylabel("best fitness so far")
    ax.set_title("Evolutionary methods on %s" % os.path.basename(args.planning))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out_dir, "methods.png"), dpi=120)
    json.dump(summary, open(os.path.join(args.out_dir, "methods.json"), "w"), indent=2)
    for method in methods:
        print("methods.py: %-6s final best fitness, mean over seeds %.4f" % (method, summary["methods"][method]["final_best_mean"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("convergence")
    c.add_argument("plan_dir")
    c.add_argument("out")
    m = sub.add_parser("compare")
    m.add_argument("dmc_plan")
    m.add_argument("planning")
    m.add_argument("out_dir")
    m.add_argument("--methods", default="isres,crs2,esch")
    m.add_argument("--seeds", default="1,2")
    m.add_argument("--evaluations", type=int, default=120)
    m.add_argument("--population", type=int, default=24)
    m.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    convergence(args) if args.cmd == "convergence" else compare(args)


if __name__ == "__main__":
    main()
