"""A one-line text progress bar on stderr (no dependency), for sweeps, optimisation and the report.

On a terminal the bar redraws in place; elsewhere (a log file, a pipe) a ``\\r`` would run it into the
lines around it, so it writes plain lines instead, one per tenth of the work."""

from __future__ import annotations

import sys
import time


class Progress:
    """``update(done)`` redraws ``label [####    ] done/total unit, elapsed, remaining``; a newline at the end."""

    def __init__(self, total: int, enabled: bool = True, label: str = "", unit: str = "chunks"):
        self.total, self.enabled, self.label, self.unit = max(int(total), 1), enabled, label, unit
        self.start = time.perf_counter()
        self.first = None  # (time, done) at the first update: the rate excludes compilation
        self.open = False  # a line is drawn and not yet ended
        self.terminal = getattr(sys.stderr, "isatty", lambda: False)()
        self.tenth = -1  # the last tenth written as a plain line (not a terminal)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """End the bar's line (so a following message, e.g. an error, starts on its own line)."""
        if self.open:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self.open = False

    def update(self, done: int) -> None:
        if not self.enabled:
            return
        done = int(done)
        width = 30
        bar = "#" * round(width * done / self.total)
        now = time.perf_counter()
        if self.first is None:
            self.first = (now, done)
        since, base = self.first
        rate = (now - since) / (done - base) if done > base else None
        left = f", ~{rate * (self.total - done):.1f} s left" if rate is not None and done < self.total else ""
        text = (
            f"{self.label} [{bar:<{width}}] {done}/{self.total} {self.unit}, {now - self.start:.1f} s{left}"
        )
        if not self.terminal:  # plain lines, at most one per tenth, so a log stays readable and short
            tenth = 10 * done // self.total
            if tenth > self.tenth:
                self.tenth = tenth
                sys.stderr.write(text + "\n")
                sys.stderr.flush()
            return
        end = "\n" if done >= self.total else ""
        sys.stderr.write(f"\r{text}{end}")
        sys.stderr.flush()
        self.open = not end
