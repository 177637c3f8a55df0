"""Headless rendering: PNGs of the scene and the head camera, a short video, the CLI verb."""

from __future__ import annotations

import argparse
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from sim.errors import RenderError, UnknownSimEntity
from sim.render import SceneRenderer, VideoRecorder, mp4_available, render_views, write_gif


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


def test_gif_of_a_run_is_small_and_loops(kitchen, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    recorder = VideoRecorder(kitchen.world, "scene", fps=10.0, width=160, height=120)
    kitchen.control.move_base(0.3, 1.2, 1.5708)
    path = recorder.save_gif(tmp_path / "run.gif", width=80, max_frames=4)
    frames = iio.imread(path, index=None)
    assert 2 <= len(frames) <= 4 and frames.shape[1:3] == (60, 80)
    assert not np.array_equal(frames[0], frames[-1])
    meta = iio.immeta(path, index=0)
    assert meta["loop"] == 0 and meta["duration"] >= 100  # each frame stands for >= 1/fps
    with pytest.raises(RenderError, match="GIF width"):
        write_gif(tmp_path / "x.gif", recorder.frames, 10.0, width=4)


def test_cli_sim_render_video_writes_the_files_the_readme_shows(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """``taskexec sim render --out docs/images --video`` writes what the README shows (here with a
    short stand-in for the 30 s scripted pick-and-place, and a tiny GIF)."""
    import re

    import sim.scripts
    from executive.cli import main

    def short_run(sim, *args):  # type: ignore[no-untyped-def]
        x, y, yaw = sim.control.base_pose()
        return (sim.control.move_base(x, y, yaw + 0.6),)

    monkeypatch.setattr(sim.scripts, "pick_and_place", short_run)
    args = ["sim", "render", "--out", str(tmp_path), "--video", "--gif-width", "96", "--gif-frames", "5"]
    assert main(args) == 0
    printed = [Path(line).name for line in capsys.readouterr().out.split()]
    names = ["scene.png", "head_camera.png", "pick_and_place.gif"]
    names.insert(2, "pick_and_place.mp4" if mp4_available() else printed[2])
    assert printed == names and all((tmp_path / n).stat().st_size > 500 for n in names)
    gif = iio.imread(tmp_path / "pick_and_place.gif", index=None)
    assert len(gif) <= 5 and gif.shape[2] == 96
    readme = (Path(__file__).parents[2] / "README.md").read_text(encoding="utf-8")
    assert "taskexec sim render --out docs/images --video" in readme
    shown = set(re.findall(r"docs/images/([\w.]+)", readme))
    assert set(names) <= shown  # every file the command writes is one the README shows or links
    assert main([*args[:-4], "--gif-frames", "0"]) == 2
