#!/usr/bin/env python3
"""Where the joint controller's instructions go: the qemu plugin's per-address counts (pcs=FILE) mapped to
source functions with addr2line, per tick.

Usage: insn_profile.py ADDR2LINE ELF PCS_FILE TICKS [--json OUT] [--lines N]

Every static function of the controller is inlined at -O2, so each address is attributed through its
inline chain (addr2line -f -i): to the innermost function that is a stage of the controller, i.e. not one
of the arithmetic or byte-packing helpers (fixed.h, put/get in protocol.c), which count towards the stage
that uses them. Prints "profile: <stage> <instructions per tick>" lines, largest first, and their sum;
--lines N also prints the N source lines (innermost, file:line) that execute the most instructions.
"""
import json
import subprocess
import sys

# Helpers that are not stages: their instructions belong to the function they were inlined into.
HELPERS = {"dmc_fw_round_shift", "dmc_fw_floor_shift", "dmc_fw_sat32", "dmc_fw_clamp", "dmc_fw_add", "dmc_fw_mul", "inc16", "put16",
           "put32", "get16", "get32", "as_i32", "as_u32"}


def read_counts(path):
    counts = {}
    with open(path) as f:
        for n, line in enumerate(f, 1):
            parts = line.split()
            if len(parts) != 2:
                sys.exit("insn_profile: %s:%d: expected 'ADDRESS COUNT', got %r" % (path, n, line.strip()))
            pc = int(parts[0], 16)
            counts[pc] = counts.get(pc, 0) + int(parts[1])  # a block translated twice has two counters
    if not counts:
        sys.exit("insn_profile: %s holds no address" % path)
    return counts


def inline_chains(addr2line, elf, pcs):
    """{pc: [innermost function, ..., outermost function]} from one addr2line run."""
    query = "\n".join("0x%x" % pc for pc in pcs) + "\n"
    out = subprocess.run([addr2line, "-a", "-f", "-i", "-e", elf], input=query, capture_output=True, text=True,
                         check=True).stdout.splitlines()
    chains, pc, i = {}, None, 0
    while i < len(out):
        line = out[i]
        if line.startswith("0x"):
            pc = int(line, 16)
            chains[pc] = []
            i += 1
            continue
        loc = out[i + 1].strip() if i + 1 < len(out) else "?"
        chains[pc].append((line.strip(), loc.split(" ")[0].rsplit("/", 1)[-1]))  # (function, file:line)
        i += 2
    return chains


def stage_of(chain):
    for fn, _ in chain:
        if fn not in HELPERS and fn != "??":
            return fn
    return chain[-1][0] if chain else "??"


def main(argv):
    json_out, lines = None, 0
    for opt in ("--json", "--lines"):
        if opt in argv:
            k = argv.index(opt)
            if opt == "--json":
                json_out = argv[k + 1]
            else:
                lines = int(argv[k + 1])
            argv = argv[:k] + argv[k + 2:]
    if len(argv) != 4:
        sys.exit(__doc__)
    addr2line, elf, pcs_file, ticks = argv[0], argv[1], argv[2], int(argv[3])
    counts = read_counts(pcs_file)
    chains = inline_chains(addr2line, elf, sorted(counts))
    stages = {}
    for pc, n in counts.items():
        s = stage_of(chains.get(pc, []))
        stages[s] = stages.get(s, 0) + n
    per_tick = sorted(((s, n / ticks) for s, n in stages.items()), key=lambda x: -x[1])
    for s, v in per_tick:
        print("profile: %-28s %6.1f" % (s, v))
    print("profile: %-28s %6.1f" % ("(sum)", sum(v for _, v in per_tick)))
    by_line = {}
    for pc, n in counts.items():
        chain = chains.get(pc, [])
        key = "%s (%s)" % (chain[0][1], stage_of(chain)) if chain else "??"
        by_line[key] = by_line.get(key, 0) + n
    for key, n in sorted(by_line.items(), key=lambda x: -x[1])[:lines]:
        print("line: %-44s %6.1f" % (key, n / ticks))
    if json_out:
        with open(json_out, "w") as f:
            json.dump({s: round(v, 2) for s, v in per_tick}, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1:])
