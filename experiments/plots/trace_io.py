"""Reading vfgrasp's trace.csv files (shared by the plot scripts)."""
import csv


def read_trace(path):
    """Columns of a trace.csv as lists of floats, by name."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {name: [] for name in header}
    for row in body:
        for name, value in zip(header, row):
            cols[name].append(float(value))
    return cols
