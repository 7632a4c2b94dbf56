#!/usr/bin/env python3
"""The co-simulation's multi-rate convergence figures from the gtest JSON report of
Cosim.MultiRateMechanicsConvergesToTheAll40kHzReference (its RecordProperty values), as percentages.

Usage: convergence.py GTEST_JSON OUT_JSON
Writes {"trajectory_max_pct", "impulse_max_pct", "sample_max_pct"} (read by summarize.py).
"""
import json
import sys

TEST = "MultiRateMechanicsConvergesToTheAll40kHzReference"
PROPS = {"trajectory_max_pct": "worst_trajectory_error_of_range", "impulse_max_pct": "worst_contact_impulse_error_of_rms",
         "sample_max_pct": "worst_contact_sample_error_of_rms"}


def main(argv):
    if len(argv) != 2:
        sys.exit(__doc__)
    report = json.load(open(argv[0]))
    cases = [t for s in report.get("testsuites", []) for t in s.get("testsuite", []) if t.get("name") == TEST]
    if len(cases) != 1:
        sys.exit("convergence.py: %s: expected one %s result, found %d" % (argv[0], TEST, len(cases)))
    case = cases[0]
    if case.get("failures"):
        sys.exit("convergence.py: %s failed: %s" % (TEST, case["failures"]))
    missing = [p for p in PROPS.values() if p not in case]
    if missing:
        sys.exit("convergence.py: %s: %s lacks %s" % (argv[0], TEST, ", ".join(missing)))
    out = {k: 100.0 * float(case[p]) for k, p in PROPS.items()}
    with open(argv[1], "w") as f:
        json.dump(out, f, indent=1)
    print(json.dumps(out))


if __name__ == "__main__":
    main(sys.argv[1:])
