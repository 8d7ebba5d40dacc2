"""The command line's progress bar: on stderr, only when it is a terminal and a solve has run for a second.

One line, redrawn in place: the search's label (the bracket's two searches are told apart), the phase's
share done, the time since the first search began and an estimate of what is left of the phase (its own
rate so far: a later phase may take longer), and the best ρ found so far.
"""

from __future__ import annotations

import math
import os
import sys
import time
from typing import Callable, Optional


def duration(seconds: float) -> str:
    """m:ss, or h:mm:ss from an hour."""
    s = int(round(seconds))
    h, rest = divmod(s, 3600)
    return f"{h}:{rest // 60:02d}:{rest % 60:02d}" if h else f"{s // 60}:{s % 60:02d}"


class ProgressBar:
    """A solve's progress callback (``solve(…, progress=bar)``) that draws the bar; ``next_search(label)``
    before each search of a run that makes more than one."""

    DELAY = 1.0      # s before the first drawing: a quick solve shows no bar
    INTERVAL = 0.1   # s between drawings
    MIN_WIDTH, MAX_WIDTH = 10, 30  # characters of the bar itself
    WORDS = len("100% step 1, 0:00:00 elapsed, ~0:00:00 left, ρ̂ = 0.0000 N·m")  # what the bar leaves room for

    def __init__(self, enabled: bool, stream=None, unit: str = "N·m", clock: Callable[[], float] = time.monotonic):
        self.stream = stream or sys.stderr
        self.unit = unit
        self.clock = clock
        self.enabled = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = clock()
        self.label = ""
        self.last_drawn: Optional[float] = None
        self.drawn = 0  # characters on the line now
        self._phase = None  # (phase, started at, done then): the estimate uses this phase's own rate

    def next_search(self, label: str) -> None:
        self.label = label
        self._phase = None

    def __call__(self, done: int, total: int, incumbent: float, phase: str = "search") -> bool:
        if not self.enabled:
            return True
        now = self.clock()
        if self._phase is None or self._phase[0] != phase or done < self._phase[2]:
            self._phase = (phase, now, done)
        if now - self.start < self.DELAY or (self.last_drawn is not None and now - self.last_drawn < self.INTERVAL):
            return True
        self.last_drawn = now
        self._draw(self._line(done, total, incumbent, phase, now))
        return True

    def _line(self, done: int, total: int, incumbent: float, phase: str, now: float) -> str:
        frac = min(1.0, done / total) if total > 0 else 0.0
        text = f"{100 * frac:3.0f}% {phase}, {duration(now - self.start)} elapsed"
        _, since, done_then = self._phase
        if done > done_then and now > since and done < total:
            rate = (done - done_then) / (now - since)
            text += f", ~{duration((total - done) / rate)} left"
        if math.isfinite(incumbent):
            text += f", ρ̂ = {incumbent:.4f} {self.unit}"
        label = f"{self.label} " if self.label else ""
        # the bar takes what the label and the words leave of the line (a width that stays put); a line wider
        # than the terminal would wrap and not be redrawn in place, so it is cut at the end (ρ̂ first)
        columns = self._columns() - 1
        width = max(self.MIN_WIDTH, min(self.MAX_WIDTH, columns - len(label) - 3 - self.WORDS))
        fill = int(round(frac * width))
        return f"{label}[{'#' * fill}{'.' * (width - fill)}] {text}"[:columns]

    def _draw(self, line: str) -> None:
        self.stream.write("\r" + line.ljust(self.drawn))
        self.stream.flush()
        self.drawn = len(line)

    def _columns(self) -> int:
        try:
            return os.get_terminal_size(self.stream.fileno()).columns or 80  # 0: a terminal that has no size
        except (AttributeError, OSError, ValueError):
            return 80

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\r" + " " * self.drawn + "\r")
            self.stream.flush()
            self.drawn = 0
