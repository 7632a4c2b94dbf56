#!/usr/bin/env python3
"""The machine the main job's timings come from (issue 17: the same code runs at different speeds on machines
of the same kind, so a timed figure names its machine).

Writes {"format": 1, "cpu": model name, "logical_cpus": n, "kernel": release} from /proc/cpuinfo and uname;
the clock, caches and load average come from each benchmark's own context (google-benchmark records them).

usage: machine.py OUT.json [--cpuinfo FILE]
"""
import argparse
import json
import os
import sys


def describe(cpuinfo):
    """{"cpu", "logical_cpus"} from /proc/cpuinfo's text: x86's "model name" with its family and model numbers
    (a VM may show only "AMD EPYC", and the numbers tell the generation), or ARM's "Hardware"."""
    fields, n = {}, 0
    for line in cpuinfo.splitlines():
        key, _, val = line.partition(":")
        key, val = key.strip(), val.strip()
        if key == "processor":
            n += 1
        elif val and key not in fields:
            fields[key] = val
    model = fields.get("model name") or fields.get("Hardware") or "unknown"
    if "cpu family" in fields and "model" in fields:
        model += " (family %s, model %s)" % (fields["cpu family"], fields["model"])
    return {"cpu": model, "logical_cpus": n or None}


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--cpuinfo", default="/proc/cpuinfo")
    a = ap.parse_args(argv)
    try:
        with open(a.cpuinfo) as f:
            m = describe(f.read())
    except OSError as e:
        print("machine.py: %s" % e, file=sys.stderr)
        return 2
    m = dict({"format": 1}, **m, kernel=os.uname().release)
    with open(a.out, "w") as f:
        json.dump(m, f, indent=1)
    print("machine: %s, %s logical CPUs" % (m["cpu"], m["logical_cpus"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
