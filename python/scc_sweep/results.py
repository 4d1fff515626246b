"""The results file: one CSV row per finished run, appended and flushed to disk at once.

Rows are keyed on the run's hash (`spec.run_key`), so a run is written once: a task that a
dead worker's replacement computes again, or a sweep started again, adds no second row.
Floats are written with Python's repr, which reads back to the same double.
"""
import csv
import os
import pathlib

# A finished run's status: "ok", or "error" (the FMU refused a value or the simulation
# failed; the message says why). Both count as done; `--retry-failed` runs errors again.
DONE = ("ok", "error")


class ResultsFile:
    """Appends rows to `path` under a fixed header; knows the keys already there."""

    def __init__(self, path, columns, create=True):
        self.path = pathlib.Path(path)
        self.columns = list(columns)
        self.rows = {}
        if self.path.exists() and self.path.stat().st_size > 0:
            self._load()
        elif create:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with open(self.path, "w", newline="") as f:
                csv.writer(f).writerow(self.columns)
                f.flush()
                os.fsync(f.fileno())

    def _load(self):
        repair_last_line(self.path)
        with open(self.path, newline="") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            if header != self.columns:
                missing = [c for c in self.columns if c not in header]
                extra = [c for c in header if c not in self.columns]
                raise ValueError(f"{self.path} was written by another kind of sweep (columns differ: "
                                 f"missing {missing}, extra {extra}); give another --out")
            for row in reader:
                self.rows[row["key"]] = row

    def done(self, retry_failed=False):
        """Keys of the runs that need no new run."""
        ok = ("ok",) if retry_failed else DONE
        return {k for k, r in self.rows.items() if r["status"] in ok}

    def append(self, row):
        """Writes one row (a dict over the columns) unless its key is there with a final
        status; returns whether it was written."""
        key = row["key"]
        old = self.rows.get(key)
        if old is not None and (old["status"] == "ok" or old["status"] == row["status"]):
            return False
        with open(self.path, "a", newline="") as f:
            csv.writer(f).writerow([format_value(row.get(c)) for c in self.columns])
            f.flush()
            os.fsync(f.fileno())
        self.rows[key] = {c: format_value(row.get(c)) for c in self.columns}
        return True


def format_value(value):
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def repair_last_line(path):
    """Cuts a last line that a killed client left half written (no newline at its end)."""
    with open(path, "rb+") as f:
        data = f.read()
        if data and not data.endswith(b"\n"):
            f.truncate(data.rfind(b"\n") + 1)


def read_rows(path):
    """Every row of a results file as dicts of strings; the last row of a key wins (a run
    that failed and was retried later)."""
    repair_last_line(path)
    with open(path, newline="") as f:
        rows = {}
        for row in csv.DictReader(f):
            rows[row["key"]] = row
    return list(rows.values())
