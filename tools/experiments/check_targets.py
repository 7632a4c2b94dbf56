#!/usr/bin/env python3
"""Checks every quantitative target of dmc (tools/experiments/targets.yaml) against a results summary.

Usage: check_targets.py RESULTS_DIR [--targets FILE] [--summary FILE]

Reads RESULTS_DIR/summary.json (summarize.py; or --summary FILE), prints the table
`target | bound | measured | pass`, writes it to RESULTS_DIR/targets.md and RESULTS_DIR/targets.json, and
exits 1 when any target is missed. A figure that is missing from the summary or null is a miss ("not
measured"), never a pass. A bad targets file (unknown comparison, a missing or unknown field, an unknown
top-level key) or an unreadable summary is an error naming the file and the entry: exit 2.
"""
import argparse
import json
import math
import operator
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_TARGETS = os.path.join(HERE, "targets.yaml")
NUMERIC = {"<=": operator.le, ">=": operator.ge, "<": operator.lt, ">": operator.gt, "==": operator.eq}
BOOLEAN = {"true": True, "false": False}
SYMBOL = {"<=": "≤", ">=": "≥", "<": "<", ">": ">", "==": "="}
TOP_LEVEL = {"format", "targets"}
REQUIRED = ("key", "what", "comparison")
NUMERIC_FIELDS = ("bound", "unit")


class BadInput(Exception):
    """A targets or summary file that cannot be used; the message names the file and the entry."""


def parse_file(path, parse, syntax_error, kind):
    """parse(file) of the file at path; an unreadable or malformed file is BadInput naming it."""
    try:
        with open(path) as f:
            return parse(f)
    except OSError as e:
        raise BadInput("%s: cannot be read (%s)" % (path, e.strerror))
    except syntax_error as e:
        raise BadInput("%s: not valid %s (%s)" % (path, kind, e))


def load_targets(path):
    """The targets of a targets file, validated: [{key, what, comparison, bound, unit}], comparison a string."""
    import yaml
    doc = parse_file(path, yaml.safe_load, yaml.YAMLError, "YAML")
    if not isinstance(doc, dict):
        raise BadInput("%s: expected a mapping with 'targets:'" % path)
    unknown = sorted(set(doc) - TOP_LEVEL)
    if unknown:
        raise BadInput("%s: unknown top-level key '%s' (allowed: %s)" % (path, unknown[0], ", ".join(sorted(TOP_LEVEL))))
    if doc.get("format", 1) != 1:
        raise BadInput("%s: format %r, this checker reads format 1" % (path, doc["format"]))
    entries = doc.get("targets")
    if not isinstance(entries, list) or not entries:
        raise BadInput("%s: 'targets' must be a non-empty list" % path)
    targets, seen = [], set()
    for i, e in enumerate(entries, 1):
        t = check_entry(path, i, e)
        if (t["key"], t["comparison"]) in seen:
            raise BadInput("%s: target %d (%s): the same key and comparison twice" % (path, i, t["key"]))
        seen.add((t["key"], t["comparison"]))
        targets.append(t)
    return targets


def check_entry(path, i, e):
    where = "%s: target %d" % (path, i)
    if not isinstance(e, dict):
        raise BadInput("%s: expected a mapping (key, what, comparison, bound, unit)" % where)
    if isinstance(e.get("key"), str):
        where += " (%s)" % e["key"]
    for f in REQUIRED:
        if f not in e:
            raise BadInput("%s: missing field '%s'" % (where, f))
    for f in ("key", "what"):
        if not isinstance(e[f], str) or not e[f].strip():
            raise BadInput("%s: '%s' must be a non-empty string" % (where, f))
    comparison = e["comparison"]
    if isinstance(comparison, bool):  # YAML reads a bare true / false as a boolean
        comparison = "true" if comparison else "false"
    if comparison not in NUMERIC and comparison not in BOOLEAN:
        raise BadInput("%s: unknown comparison %r (one of %s, true, false)" % (where, e["comparison"], ", ".join(NUMERIC)))
    allowed = set(REQUIRED) | (set(NUMERIC_FIELDS) if comparison in NUMERIC else set())
    extra = sorted(set(e) - allowed)
    if extra:
        raise BadInput("%s: unknown field '%s' for comparison %s" % (where, extra[0], comparison))
    t = {"key": e["key"], "what": e["what"].strip(), "comparison": comparison, "bound": None, "unit": ""}
    if comparison in NUMERIC:
        for f in NUMERIC_FIELDS:
            if f not in e:
                raise BadInput("%s: missing field '%s'" % (where, f))
        bound = e["bound"]
        if isinstance(bound, bool) or not isinstance(bound, (int, float)) or not math.isfinite(bound):
            hint = " (YAML 1.1 reads 1e-9 as a string: write 1.0e-9)" if isinstance(bound, str) else ""
            raise BadInput("%s: bound %r is not a finite number%s" % (where, bound, hint))
        if not isinstance(e["unit"], str):
            raise BadInput("%s: unit must be a string (\"\" for none)" % where)
        t["bound"], t["unit"] = bound, e["unit"]
    return t


def load_summary(path):
    """{key: value} of a summary.json; keys starting with '_' are notes about the file, not figures."""
    doc = parse_file(path, json.load, ValueError, "JSON")
    if not isinstance(doc, dict):
        raise BadInput("%s: expected an object of {key: {\"dmc\": value, ...}}" % path)
    values = {}
    for k, entry in doc.items():
        if k.startswith("_"):
            continue
        if not isinstance(entry, dict) or "dmc" not in entry:
            raise BadInput("%s: key %s: expected {\"dmc\": value, ...}" % (path, k))
        values[k] = entry["dmc"]
    return values


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def evaluate(t, values):
    """(passed, note) of one target; note says why a miss is one."""
    v = values.get(t["key"])
    if v is None:
        return False, "not measured" if t["key"] in values else "not measured (no such key in the summary)"
    if t["comparison"] in BOOLEAN:
        if not isinstance(v, bool):
            return False, "not a boolean"
        return v is BOOLEAN[t["comparison"]], ""
    if not is_number(v):
        return False, "not a number"
    return NUMERIC[t["comparison"]](v, t["bound"]), ""


def number(v):
    if isinstance(v, int) or (isinstance(v, float) and v.is_integer() and abs(v) < 1e15):
        return "%d" % v
    return re.sub(r"e([+-])0*(\d)", r"e\1\2", "%.4g" % v)  # 1e-09 -> 1e-9


def with_unit(text, unit):
    return text + (" " + unit if unit else "")


def bound_text(t):
    if t["comparison"] in BOOLEAN:
        return t["comparison"]
    return with_unit(SYMBOL[t["comparison"]] + " " + number(t["bound"]), t["unit"])


def measured_text(t, values):
    v = values.get(t["key"])
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "true" if v else "false"
    if is_number(v):
        return with_unit(number(v), t["unit"])
    return repr(v)


def check(targets, values):
    rows = []
    for t in targets:
        ok, note = evaluate(t, values)
        rows.append(dict(t, measured=values.get(t["key"]), measured_text=measured_text(t, values), bound_text=bound_text(t),
                         passed=ok, note=note))
    return rows


def verdict(r):
    return "pass" if r["passed"] else "MISS" + (" (%s)" % r["note"] if r["note"] else "")


def table(rows, with_what):
    """A pipe table: markdown, and aligned so that it reads in a terminal too."""
    head = ["target", "bound", "measured", "pass"]
    body = [["`%s`: %s" % (r["key"], r["what"]) if with_what else r["key"], r["bound_text"], r["measured_text"], verdict(r)]
            for r in rows]
    widths = [max(len(x[c]) for x in [head] + body) for c in range(4)]
    line = lambda cells: "| " + " | ".join(c.ljust(w) for c, w in zip(cells, widths)) + " |"
    return "\n".join([line(head), "|" + "|".join("-" * (w + 2) for w in widths) + "|"] + [line(b) for b in body]) + "\n"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--targets", default=DEFAULT_TARGETS)
    ap.add_argument("--summary", default=None, help="default: RESULTS/summary.json")
    a = ap.parse_args(argv)
    try:
        targets = load_targets(a.targets)
        values = load_summary(a.summary or os.path.join(a.results, "summary.json"))
    except BadInput as e:
        print("check_targets.py: error: %s" % e, file=sys.stderr)
        return 2
    rows = check(targets, values)
    misses = [r["key"] for r in rows if not r["passed"]]
    print(table(rows, with_what=False), end="")
    os.makedirs(a.results, exist_ok=True)
    with open(os.path.join(a.results, "targets.md"), "w") as f:
        f.write("# dmc targets (%s)\n\n" % os.path.basename(a.targets) + table(rows, with_what=True))
    with open(os.path.join(a.results, "targets.json"), "w") as f:
        json.dump({"passed": not misses, "misses": misses,
                   "targets": [{k: r[k] for k in ("key", "what", "comparison", "bound", "unit", "measured", "passed", "note")}
                               for r in rows]}, f, indent=2, ensure_ascii=False)
        f.write("\n")
    if misses:
        print("check_targets.py: %d of %d targets missed: %s" % (len(misses), len(rows), ", ".join(misses)))
        return 1
    print("check_targets.py: all %d targets met" % len(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
