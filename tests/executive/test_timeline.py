"""The execution timeline plot is written and shows every step."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg

from executive.monitor import Replan, ReplanReason, RequestResult, StepOutcome, StepResult
from executive.timeline import plot_timeline


def test_timeline_png_is_written(tmp_path: Path) -> None:
    steps = (
        StepResult(0, 0, "(move robot a b)", StepOutcome.SUCCESS, 6.0, start=0.0),
        StepResult(0, 1, "(grasp robot h cup b)", StepOutcome.FAILURE, 3.0, start=6.0),
        StepResult(1, 0, "(grasp robot h cup b)", StepOutcome.SUCCESS, 4.0, start=9.0),
    )
    replan = Replan(1, ReplanReason.SKILL_FAILED, "slipped", "(grasp robot h cup b)", 0.01, time=9.0)
    res = RequestResult(True, "g", "g", (), (), (), (), steps, (replan,), None, False, (), {})
    path = plot_timeline([res, res], tmp_path / "t" / "timeline.png", labels=["one", "two"])
    image = mpimg.imread(path)
    assert image.shape[0] > 100 and image.shape[1] > 500
    # the failure's red is in the picture
    red = (image[..., 0] > 0.8) & (image[..., 1] < 0.3) & (image[..., 2] < 0.3)
    assert red.sum() > 50
