"""Training progress on stderr: a tqdm bar when stderr is a terminal, otherwise one plain line
per round (``gps junction: 480/1500 env steps, round 2, cost 12.3, 14 s``) so redirected logs
and CI still show where a run is."""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

from tqdm import tqdm


class Progress:
    """Progress of one run towards ``budget`` env steps (starting at ``initial``)."""

    def __init__(self, budget: int, initial: int, desc: str, stream: TextIO | None = None,
                 tty: bool | None = None) -> None:
        self.stream = sys.stderr if stream is None else stream
        self.budget, self.desc = budget, desc
        self.t0 = time.perf_counter()
        if tty is None:
            isatty = getattr(self.stream, "isatty", None)
            tty = bool(isatty and isatty())
        self.bar: Any = None
        if tty:
            self.bar = tqdm(total=budget, initial=min(initial, budget), unit="step",
                            file=self.stream, desc=desc, dynamic_ncols=True)
        else:
            self.line(f"{initial}/{budget} env steps")

    def line(self, text: str) -> None:
        """One progress line (without a bar)."""
        print(f"{self.desc}: {text}", file=self.stream, flush=True)

    def steps(self, n: int) -> None:
        """``n`` more env steps inside a round (moves the bar; lines only come per round)."""
        if self.bar is not None:
            self.bar.update(max(0, min(n, self.budget - self.bar.n)))

    def round_done(self, env_steps: int, round_index: int, cost: float) -> None:
        """A round ended at ``env_steps`` with evaluation cost ``cost``."""
        if self.bar is not None:
            self.bar.update(min(env_steps, self.budget) - self.bar.n)
            self.bar.set_postfix(round=round_index, cost=f"{cost:.1f}")
        else:
            self.line(f"{env_steps}/{self.budget} env steps, round {round_index}, "
                      f"cost {cost:.1f}, {time.perf_counter() - self.t0:.0f} s")

    def close(self, final: str | None = None) -> None:
        """Close the bar and print ``final`` (the run's closing line) if given."""
        if self.bar is not None:
            self.bar.close()
            self.bar = None
        if final:
            self.line(final)
