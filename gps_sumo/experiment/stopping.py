"""When a run stops before its budget: the convergence rule of the ``stop`` section.

After every round the loop asks :func:`converged` with the evaluation costs so far (``cost_mean``
of every ``metrics.csv`` row, row 0 the initial policy). The rule holds when none of the last
``patience`` rounds improved on the best cost before them by more than ``rel_tol`` of it: the
learning curve has flattened (or is getting worse). The evaluation is deterministic on fixed,
seeded starts, so a flat curve is the policy not changing for the better, not noise. The run then
stops, and says why: "converged" only when some round beat the initial policy (row 0) by more
than ``rel_tol``; otherwise "not improving" (the flat curve never left its start).

``stop.patience`` 0 turns the rule off (the run uses its whole ``steps`` budget). Unset, it is the
learner's ``default_patience`` when the run sets no ``steps`` (then ``steps`` is the learner's
``default_steps``, a cap) and 0 when it does, so an explicit budget is used in full unless
``stop.patience`` is given too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence


def converged(costs: Sequence[float], patience: int, rel_tol: float) -> str | None:
    """Why the run stops (``"converged: ..."`` or ``"not improving: ..."``, see the module
    docstring), or None while the rule does not hold (always with ``patience`` 0, or fewer than
    ``patience + 1`` evaluations). ``costs``: ``(n_rows,)``, row 0 the initial policy."""
    if patience <= 0 or len(costs) <= patience:
        return None
    earlier = [c for c in costs[:-patience] if math.isfinite(c)]
    if not earlier:
        return None
    best = min(earlier)
    recent = [c for c in costs[-patience:] if math.isfinite(c)]
    if recent and min(recent) < best - rel_tol * abs(best):
        return None
    flat = (f"the evaluation cost has not improved by more than {rel_tol:.0%} in the last "
            f"{patience} rounds (best {best:.4g} before them)")
    initial = costs[0]
    trained = [c for c in costs[1:] if math.isfinite(c)]
    if math.isfinite(initial) and not (trained and min(trained) < initial
                                       - rel_tol * abs(initial)):
        return (f"not improving: {flat}, and no round beat the initial policy's "
                f"{initial:.4g} by more than {rel_tol:.0%}")
    return f"converged: {flat}"
