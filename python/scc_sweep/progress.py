"""Progress lines as a person expects them: done/total, failures, rate, time left."""
import sys
import time


def duration(seconds):
    """'45 s', '12 min', '3 h 05 min'."""
    if seconds is None:
        return "?"
    seconds = max(0, int(round(seconds)))
    if seconds < 90:
        return f"{seconds} s"
    if seconds < 5400:
        return f"{round(seconds / 60)} min"
    return f"{seconds // 3600} h {seconds % 3600 // 60:02d} min"


class Progress:
    """Prints one line per finished run (at most one a second, and always the last).

    The rate counts the runs finished since this start; the time left is the runs still to
    do at that rate."""

    def __init__(self, total, already=0, stream=sys.stdout, quiet=False, min_interval=1.0, unit="runs"):
        self.unit = unit
        self.total = total
        self.already = already
        self.done = 0
        self.failed = 0
        self.started = time.monotonic()
        self.stream = stream
        self.quiet = quiet
        self.min_interval = min_interval
        self.last_print = 0.0

    def rate_per_hour(self):
        elapsed = time.monotonic() - self.started
        return self.done / elapsed * 3600 if self.done and elapsed > 0 else None

    def left_s(self):
        rate = self.rate_per_hour()
        remaining = self.total - self.already - self.done
        return None if rate is None else remaining / rate * 3600

    def update(self, row, label=""):
        self.done += 1
        if row.get("status") != "ok":
            self.failed += 1
        now = time.monotonic()
        last = self.already + self.done == self.total
        if self.quiet or (now - self.last_print < self.min_interval and not last):
            return
        self.last_print = now
        rate = self.rate_per_hour()
        n = self.already + self.done
        status = row.get("status", "?")
        if status != "ok":
            status += ": " + str(row.get("message", ""))[:160]
        print(f"[{n:>{len(str(self.total))}}/{self.total}] {100 * n / self.total:5.1f} %  "
              f"{'?' if rate is None else f'{rate:.0f}'} {self.unit}/h  left {duration(self.left_s())}  "
              f"failed {self.failed}  | {label} {row.get('wall_s', 0):.1f} s {status}",
              file=self.stream, flush=True)
