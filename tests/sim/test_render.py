"""Headless rendering: PNGs of the scene and the head camera, a short video, the CLI verb."""

from __future__ import annotations

import argparse
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from sim.errors import UnknownSimEntity
from sim.render import SceneRenderer, VideoRecorder, mp4_available, render_views


def test_scene_and_head_camera_images(kitchen, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    kitchen.control.look_at((0.0, 2.1, 0.9))
    paths = render_views(kitchen.world, tmp_path, width=320, height=240)
    assert [p.name for p in paths] == ["scene.png", "head_camera.png"]
    for p in paths:
        image = iio.imread(p)
        assert image.shape == (240, 320, 3)
        assert image.std() > 10  # a picture, not a blank frame


def test_head_camera_sees_the_green_cup(kitchen) -> None:  # type: ignore[no-untyped-def]
    renderer = SceneRenderer(kitchen.world, 160, 120)
    kitchen.control.look_at(kitchen.world.object_position("green_cup"))
    image = renderer.render("head_camera").astype(int)
    centre = image[56:64, 76:84]
    green = (centre[..., 1] > centre[..., 0] + 40) & (centre[..., 1] > centre[..., 2] + 40)
    assert green.mean() > 0.5
    with pytest.raises(UnknownSimEntity, match="camera"):
        renderer.render("ceiling_cam")
    renderer.close()


def test_video_of_a_run(kitchen, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    recorder = VideoRecorder(kitchen.world, "scene", fps=10.0, width=160, height=120)
    kitchen.control.move_base(0.3, 1.2, 1.5708)
    files = recorder.save(tmp_path / "run.mp4")
    assert len(recorder.frames) >= 5
    if mp4_available():
        assert files == [tmp_path / "run.mp4"] and files[0].stat().st_size > 1000
    else:
        assert len(files) == len(recorder.frames)
    assert not np.array_equal(recorder.frames[0], recorder.frames[-1])


def test_cli_sim_render_writes_the_pictures(tmp_path: Path) -> None:
    from executive.commands import COMMAND_MODULES
    from executive.commands import sim as sim_command

    assert "executive.commands.sim" in COMMAND_MODULES
    parser = argparse.ArgumentParser()
    sim_command.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["sim", "render", "--out", str(tmp_path)])
    assert args.handler(args) == 0
    assert (tmp_path / "scene.png").stat().st_size > 1000
    assert (tmp_path / "head_camera.png").stat().st_size > 1000
