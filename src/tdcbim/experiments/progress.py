"""Progress of a long job on stderr: n/N, a summary, the speed in agent steps and the ETA.

Written to a log file or a pipe, a job prints one plain line per unit of work, the same
lines on every machine (the workflow's logs, the tests). On a terminal it draws one bar
instead (rich), with the same summary, speed and ETA, and its other lines above the bar.
"""

from __future__ import annotations

import time
from typing import TextIO


def duration(seconds: float) -> str:
    """'1h02m' or '3m07s'."""
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}h{m:02d}m" if h else f"{m}m{s:02d}s"


def _is_terminal(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


class Progress:
    """One line per unit of a job of `total` units on `stream` (None: silent), or a bar
    on a terminal. `close` ends the bar (a no-op for plain lines)."""

    def __init__(self, label: str, total: int, stream: TextIO | None):
        self.label, self.total, self.stream = label, total, stream
        self.t0, self.done_here = time.perf_counter(), 0
        self._bar = None
        if stream is not None and _is_terminal(stream):
            # rich only on a terminal: a job in a log file or a pipe prints plain lines without it
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, TextColumn
            from rich.progress import Progress as Bar

            console = Console(file=stream, highlight=False)
            columns = (TextColumn(f"[{label}]", markup=False), BarColumn(), MofNCompleteColumn())
            columns += (TextColumn("{task.fields[text]}", markup=False),)
            self._bar = Bar(*columns, console=console, redirect_stdout=False, redirect_stderr=False)
            self._task = self._bar.add_task(label, total=total, text="")
            self._bar.start()

    def say(self, text: str) -> None:
        if self._bar is not None:
            self._bar.console.print(f"[{self.label}] {text}", markup=False)
        elif self.stream is not None:
            print(f"[{self.label}] {text}", file=self.stream, flush=True)

    def step(self, n: int, text: str, steps: int) -> None:
        """Unit n of `total` done, `steps` agent steps each; `text` sums it up."""
        self.done_here += 1
        elapsed = time.perf_counter() - self.t0
        per = elapsed / self.done_here
        speed = steps * self.done_here / elapsed if elapsed > 0 else float("nan")
        tail = f"{speed / 1e6:.2f} M steps/s  ETA {duration(per * (self.total - n))}"
        if self._bar is not None:
            self._bar.update(self._task, completed=n, text=f"{text}  {tail}")
        elif self.stream is not None:
            print(f"[{self.label}] {n}/{self.total}  {text}  {tail}", file=self.stream, flush=True)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
            self._bar = None
