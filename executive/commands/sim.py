"""``taskexec sim render [--scenario S] --out DIR [--video]``: pictures of the simulated kitchen.

Writes ``scene.png`` (the overview camera) and ``head_camera.png`` (what the robot's head
camera sees, after it looks at the nearest placement surface); with ``--video`` also a
short video of a scripted pick-and-place, ``pick_and_place.mp4`` (a numbered PNG series
``pick_and_place_0000.png``... where no MP4 encoder is installed), and a small looping
``pick_and_place.gif`` of it that a README shows inline. ``taskexec sim render --out
docs/images --video`` writes the README's pictures. Rendering is headless (EGL).

What the video moves comes from the scenario, not from names here: the first object (by
name) on the surface where the robot starts, taken with its first hand to the first
placement that lies on another one (a place setting on a table), else to the first other
surface; ``--video-object``, ``--video-to`` and ``--video-hand`` choose otherwise.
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
from knowledge.scenario import Scenario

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
        help=f"also record a scripted pick-and-place ({VIDEO_NAME}.mp4, {VIDEO_NAME}.gif)",
    )
    render.add_argument(
        "--video-object", metavar="NAME", help="the object the video picks (default: see above)"
    )
    render.add_argument("--video-to", metavar="LOCATION", help="where the video places it")
    render.add_argument("--video-hand", metavar="HAND", help="the robot's hand that carries it")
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
        showcase = _showcase(scenario, args)
        if showcase is not None:
            for r in pick_and_place(sim, *showcase):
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


def _showcase(scenario: Scenario, args: argparse.Namespace) -> tuple[str, str, str, str] | None:
    """(object, hand, from, to) of the video's pick-and-place; None where the scenario has none.

    Raises:
        UsageError: a ``--video-*`` name the scenario does not hold (the valid ones named).
    """
    world = scenario.world
    robot = next((a for a in world.agents if a.kind == "robot"), None)
    if robot is None or not robot.hands:
        return None
    surfaces = sorted(loc.name for loc in world.locations if loc.surface is not None)
    objects = {o.name: o for o in world.objects}
    name = args.video_object or next((o for o in sorted(objects) if objects[o].on == robot.at), None)
    if name is None:
        return None
    if name not in objects:
        raise UsageError(
            f"--video-object {name!r}: no such object; the scenario has {', '.join(sorted(objects))}"
        )
    source = objects[name].on
    nested = [loc.name for loc in world.locations if loc.surface is not None and loc.part_of is not None]
    target = (
        args.video_to or next(iter(sorted(nested)), None) or next((s for s in surfaces if s != source), None)
    )
    if target is None:
        return None
    if target not in surfaces:
        raise UsageError(
            f"--video-to {target!r}: no placement surface; the scenario has {', '.join(surfaces)}"
        )
    hand = args.video_hand or robot.hands[0]
    if hand not in robot.hands:
        raise UsageError(f"--video-hand {hand!r}: the robot's hands are {', '.join(robot.hands)}")
    return name, hand, source, target
