"""``taskexec sim render [--scenario S] --out DIR [--video]``: pictures of the simulated kitchen.

Writes ``scene.png`` (the overview camera) and ``head_camera.png`` (what the robot's head
camera sees, after it looks at the nearest placement surface); with ``--video`` also a
short video of a scripted pick-and-place, ``pick_and_place.mp4`` (a numbered PNG series
``pick_and_place_0000.png``... where no MP4 encoder is installed), and a small looping
``pick_and_place.gif`` of it that a README shows inline. ``taskexec sim render --out
docs/images --video`` writes the README's pictures. Rendering is headless (EGL).
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
from pathlib import Path
from typing import Any

from executive.cli_common import add_common_arguments, check_output_dir, scenario_from_args, seed
from executive.errors import UsageError

__all__ = ["VIDEO_NAME", "register"]

logger = logging.getLogger(__name__)

#: The stem of the video files ``--video`` writes (the README shows ``docs/images/pick_and_place.*``).
VIDEO_NAME = "pick_and_place"


def register(subparsers: Any) -> None:
    """Add the ``sim`` verb with its ``render`` subcommand."""
    parser = subparsers.add_parser("sim", help="the simulated kitchen: render pictures and a video")
    sub = parser.add_subparsers(dest="sim_command", metavar="SUBCOMMAND")
    sub.required = True
    render = sub.add_parser("render", help="PNG of the scene and of the head camera (and a video)")
    add_common_arguments(render)
    render.add_argument(
        "--out", type=Path, required=True, metavar="DIR", help="directory to write images into"
    )
    render.add_argument(
        "--video",
        action="store_true",
        help=f"also record a scripted pick-and-place of green_cup ({VIDEO_NAME}.mp4, {VIDEO_NAME}.gif)",
    )
    render.add_argument(
        "--gif-width",
        type=int,
        default=480,
        metavar="PIXELS",
        help="width of the GIF, at most the MP4's 480 (default 480)",
    )
    render.add_argument(
        "--gif-frames",
        type=int,
        default=80,
        metavar="N",
        help="at most this many frames in the GIF, evenly spaced over the run (default 80)",
    )
    render.add_argument("--seed", type=seed, default=0, help="seed of the simulation's randomness")
    render.set_defaults(handler=_render)


def _render(args: argparse.Namespace) -> int:
    if args.gif_width < 16 or args.gif_frames < 1:
        raise UsageError(
            f"--gif-width must be >= 16 and --gif-frames >= 1, got {args.gif_width}, {args.gif_frames}"
        )
    check_output_dir(args.out)
    os.environ.setdefault("MUJOCO_GL", "egl")
    from sim.render import VideoRecorder, render_views
    from sim.scripts import pick_and_place
    from sim.session import Simulation

    scenario = scenario_from_args(args)
    sim = Simulation.from_world(scenario.world, seed=args.seed)
    robot = next(a for a in scenario.world.agents if a.kind == "robot")
    start = scenario.world.location(robot.at) if robot.at else None
    if start is not None and start.surface is not None:
        sim.control.look_at((start.surface.center[0], start.surface.center[1], start.surface.height))
    written = render_views(sim.world, args.out)
    if args.video:
        recorder = VideoRecorder(sim.world, "scene", fps=8.0)
        names = set(sim.world.objects)
        if {"green_cup"} <= names and "placesetting_1" in sim.world.regions:
            results = pick_and_place(sim, "green_cup", "left_hand", "sideboard", "placesetting_1")
            for r in results:
                if not r.success:
                    logger.warning("scripted run: %s", r.reason)
        else:
            sim.control.move_base(*sim.control.base_pose()[:2], sim.control.base_pose()[2] + 1.0)
        written += recorder.save(args.out / f"{VIDEO_NAME}.mp4")
        written.append(
            recorder.save_gif(
                args.out / f"{VIDEO_NAME}.gif", width=args.gif_width, max_frames=args.gif_frames
            )
        )
    for path in written:
        print(path, file=sys.stdout)
    return 0
