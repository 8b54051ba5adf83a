"""Stopping a run at a consistent point on Ctrl-C (SIGINT) or SIGTERM.

While a ``StopOnSignals`` is active, the first SIGINT or SIGTERM only records the request: the
engine's progress callback returns False at its next call (the engine then returns what it
recorded, marked interrupted), and the command stops after the current file write, saves what it
has and exits with 128 + the signal number (130 for SIGINT, 143 for SIGTERM), as a shell does
for a process killed by it. A second signal of either kind prints one line saying so, restores
the default action and re-sends itself: the process then dies at once, as by ``kill -9`` (the
checkpoints are written atomically, so at most the passage in flight is lost).
"""

from __future__ import annotations

import os
import signal
import threading

SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopOnSignals:
    """Context manager: records the first SIGINT/SIGTERM in ``signum`` instead of dying."""

    def __init__(self, resume: str = "railcorr run --resume DIR") -> None:
        # the command that continues the run, named in the second signal's line
        self.resume = resume
        self.signum: int | None = None
        self._old: dict[int, object] = {}

    @property
    def requested(self) -> bool:
        return self.signum is not None

    @property
    def name(self) -> str:
        return signal.Signals(self.signum).name if self.signum is not None else ""

    @property
    def exit_code(self) -> int:
        """128 + the signal number: 130 for SIGINT, 143 for SIGTERM."""
        return 128 + int(self.signum or 0)

    def _handler(self, signum, frame) -> None:
        if self.signum is None:
            self.signum = signum
            return
        # A second signal: say so in one line, then stop now, as the default action would.
        # os.write, not print: a signal handler may run in the middle of another write to stderr.
        name = signal.Signals(signum).name
        lead = "\n" if os.isatty(2) else ""  # off the progress bar's line
        os.write(
            2,
            f"{lead}stopped now by a second {name}: what was not yet checkpointed is lost; "
            f"`{self.resume}` continues from the last checkpoint\n".encode(),
        )
        for s in SIGNALS:
            signal.signal(s, signal.SIG_DFL)
        os.kill(os.getpid(), signum)

    def __enter__(self) -> StopOnSignals:
        if threading.current_thread() is threading.main_thread():
            for s in SIGNALS:
                self._old[s] = signal.signal(s, self._handler)
        return self

    def __exit__(self, *exc) -> None:
        for s, h in self._old.items():
            signal.signal(s, h)
        self._old.clear()
