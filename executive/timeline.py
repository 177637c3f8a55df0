"""A picture of how a run went: each step as a bar on the robot's clock, coloured by outcome,
with the replans marked where they happened (``--out DIR`` writes ``timeline.png``).

One row per request (the demo has five), so a person sees at a glance which request
needed replans and which step failed.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from executive.monitor.outcomes import RequestResult, StepOutcome

__all__ = ["OUTCOME_COLOURS", "plot_timeline"]

logger = logging.getLogger(__name__)

#: Short marks of the recovery rungs (executive.monitor.recovery) on the replan lines.
_RUNG_MARKS: dict[str, str] = {
    "retry": "retry",
    "reperceive": "look",
    "other_hand": "hand",
    "reapproach": "base",
    "replan": "plan",
    "replace": "repl",
}

#: Bar colour per step outcome.
OUTCOME_COLOURS: dict[StepOutcome, str] = {
    StepOutcome.SUCCESS: "#4caf50",
    StepOutcome.FAILURE: "#e53935",
    StepOutcome.OBJECT_NOT_FOUND: "#fb8c00",
    StepOutcome.PRECONDITION_FAILED: "#8e24aa",
    StepOutcome.EFFECT_MISSING: "#fdd835",
    StepOutcome.STOPPED: "#757575",
}

_MIN_WIDTH = 0.4  # [s] so that refused steps (0 s) still show


def plot_timeline(
    results: Sequence[RequestResult], path: Path, *, labels: Sequence[str] | None = None, title: str = ""
) -> Path:
    """Write the execution timeline of ``results`` (one row each) to ``path`` (PNG) and return it.

    Args:
        results: the requests, in the order they ran.
        path: the file to write.
        labels: a row label per request (default: the goal text).
        title: the figure title.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    rows = len(results)
    fig, ax = plt.subplots(figsize=(12, 1.2 + 0.9 * max(rows, 1)))
    names = list(labels) if labels is not None else [r.request for r in results]
    t_min = min((s.start for r in results for s in r.steps), default=0.0)
    for row, result in enumerate(results):
        y = rows - 1 - row
        for step in result.steps:
            width = max(step.sim_seconds, _MIN_WIDTH)
            ax.barh(
                y,
                width,
                left=step.start - t_min,
                height=0.6,
                color=OUTCOME_COLOURS[step.outcome],
                edgecolor="black",
                linewidth=0.4,
            )
            if step.sim_seconds > 6.0:
                ax.text(
                    step.start - t_min + width / 2,
                    y,
                    step.action.strip("()").split()[0],
                    ha="center",
                    va="center",
                    fontsize=7,
                )
        for rp in result.replans:
            x = rp.time - t_min
            ax.vlines(x, y - 0.38, y + 0.38, colors="black", linestyles="--", linewidth=1)
            label = f"r{rp.number} {_RUNG_MARKS.get(rp.rung, rp.rung)}"
            ax.text(x, y + 0.4 + 0.12 * (rp.number % 2), label, fontsize=7, ha="center")
        verdict = "ok" if result.success else ("stopped" if result.stopped else "failed")
        ax.text(1.005, (y + 0.5) / rows, verdict, transform=ax.transAxes, fontsize=8, va="center")
    ax.set_yticks(range(rows))
    ax.set_yticklabels([_short(n) for n in reversed(names)], fontsize=8)
    ax.set_xlabel("robot time [s]")
    ax.set_ylim(-0.6, rows - 0.4)
    ax.set_title(title or "execution timeline")
    handles: list[Any] = [Patch(color=c, label=o.value.replace("_", " ")) for o, c in OUTCOME_COLOURS.items()]
    handles.append(
        Line2D(
            [0], [0], color="black", linestyle="--", linewidth=1, label="replan rN (rung: look, hand, ...)"
        )
    )
    ax.legend(
        handles=handles,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.18 if rows > 1 else -0.35),
        ncol=7,
        fontsize=7,
        frameon=False,
    )
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    logger.info("timeline written to %s", path)
    return path


def _short(text: str, width: int = 38) -> str:
    return text if len(text) <= width else text[: width - 1] + "…"
