"""Shared by the experiment scripts: reading a dmc-cosim run folder's log.csv."""
import csv


def read_log(path, columns=None):
    """The log as {column: [float, ...]}; only `columns` when given (a missing one is a KeyError)."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        want = header if columns is None else list(columns)
        index = [header.index(c) if c in header else None for c in want]
        missing = [c for c, i in zip(want, index) if i is None]
        if missing:
            raise KeyError("%s: no column %s" % (path, ", ".join(missing)))
        cols = {c: [] for c in want}
        for row in r:
            for c, i in zip(want, index):
                cols[c].append(float(row[i]))
    return cols
