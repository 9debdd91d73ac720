"""Progress of a long campaign on one line: runs done, runs per second, expected end."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from datetime import datetime, timedelta


def progress_line(
    done: int, total: int, elapsed_s: float, now: datetime, label: str = "campaign"
) -> str:
    """ "campaign: 37/80 runs, 2.9 runs/s, expected end 06:55:12 (in 15 s)"."""
    rate = done / elapsed_s if elapsed_s > 0 else 0.0
    line = f"{label}: {done}/{total} runs, {rate:.1f} runs/s"
    if done >= total:
        return f"{line}, done in {elapsed_s:.0f} s"
    if rate <= 0:
        return f"{line}, expected end unknown"
    remaining_s = (total - done) / rate
    end = now + timedelta(seconds=remaining_s)
    return f"{line}, expected end {end:%H:%M:%S} (in {remaining_s:.0f} s)"


class Progress:
    """Prints `progress_line` to `stream` at most every `interval_s` and at the last run; on a
    terminal it rewrites one line (default every 1 s), elsewhere it writes a line each time
    (default every 10 s, so that logs stay short)."""

    def __init__(
        self,
        total: int,
        stream=sys.stderr,
        interval_s: float | None = None,
        clock: Callable[[], float] = time.monotonic,
        label: str = "campaign",
    ):
        self.total = total
        self.label = label
        self.stream = stream
        self.clock = clock
        self.start = clock()
        # The first line waits one interval: a rate over the workers' start-up alone misleads.
        self._last_print = self.start
        self._tty = bool(getattr(stream, "isatty", lambda: False)())
        self.interval_s = interval_s if interval_s is not None else (1.0 if self._tty else 10.0)

    def elapsed_s(self) -> float:
        """Seconds since the campaign started."""
        return self.clock() - self.start

    def __call__(self, done: int) -> None:
        """Report that `done` runs have finished."""
        t = self.clock()
        if done < self.total and t - self._last_print < self.interval_s:
            return
        self._last_print = t
        line = progress_line(done, self.total, t - self.start, datetime.now(), self.label)
        end = "\n" if done >= self.total or not self._tty else ""
        # On a terminal: back to the line start, and clear what a longer line left behind.
        self.stream.write(("\r" + line + "\x1b[K" if self._tty else line) + end)
        self.stream.flush()
