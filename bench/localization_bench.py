"""Benchmark: how well the base knows where it is, with and without the laser, and what a scan costs.

Drives the dinner kitchen's landmark route (the stops a dinner run makes, twice over:
about 40 m and 30 rad) with the base's servo, a localizer with the laser and one with
odometry alone riding on the same run, and samples both estimates against the true base
joints every 0.25 s of simulated time (moving and standing). Reports, per seed, the
median and largest position and yaw errors, and the median wall time of one scan +
match + filter update.

    python -m bench.localization_bench [--seeds 0 1 2]
"""

from __future__ import annotations

import argparse
import math
import statistics

import numpy as np

from sim.control import RobotControl
from sim.localization import LocalizationConfig, Localizer
from sim.pose_filter import wrap_angle
from sim.scene import load_world

ROUTE = [
    (0.5, -0.15, -1.5708),
    (2.0, 1.25, 1.5708),
    (0.0, 1.3, 1.5708),
    (-2.0, 1.05, 1.5708),
    (0.5, -0.15, -1.5708),
    (0.0, 1.3, 1.5708),
]


def run(seed: int, laps: int = 2) -> dict[str, float]:
    """One seeded drive; returns the error figures of both estimators and the scan cost."""
    world = load_world("dinner")
    world.reset(seed)
    control = RobotControl(world)
    spec = world.world
    seeing = Localizer(world, spec, LocalizationConfig(), np.random.default_rng([seed, 20]))
    blind = Localizer(world, spec, LocalizationConfig(laser=False), np.random.default_rng([seed, 20]))
    samples: dict[str, list[tuple[float, float]]] = {"laser": [], "odometry": []}

    def sample(_w: object) -> None:
        tx, ty, tyaw = control.base_pose()
        for key, loc in (("laser", seeing), ("odometry", blind)):
            x, y, yaw = loc.pose()
            samples[key].append((math.hypot(x - tx, y - ty), abs(wrap_angle(yaw - tyaw))))

    world.add_ticker(sample, 0.25, "bench_sample")
    for _ in range(laps):
        for target in ROUTE:
            control.move_base(*target, timeout=30.0)
            world.step(0.5)
    out: dict[str, float] = {}
    for key, errs in samples.items():
        pos = [e for e, _ in errs]
        yaw = [math.degrees(t) for _, t in errs]
        out[f"{key}_median_cm"] = 100 * statistics.median(pos)
        out[f"{key}_max_cm"] = 100 * max(pos)
        out[f"{key}_median_deg"] = statistics.median(yaw)
        out[f"{key}_max_deg"] = max(yaw)
    out["scan_ms_median"] = 1000 * statistics.median(seeing.scan_seconds)
    out["fixes"] = seeing.fixes
    out["refused"] = seeing.refused
    out["sim_seconds"] = world.time
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    args = parser.parse_args(argv)
    for seed in args.seeds:
        r = run(seed)
        print(
            f"seed {seed}: laser median {r['laser_median_cm']:.2f} cm / {r['laser_median_deg']:.2f} deg, "
            f"max {r['laser_max_cm']:.2f} cm / {r['laser_max_deg']:.2f} deg; "
            f"odometry alone median {r['odometry_median_cm']:.1f} cm / {r['odometry_median_deg']:.2f} deg, "
            f"max {r['odometry_max_cm']:.1f} cm / {r['odometry_max_deg']:.2f} deg; "
            f"scan+match+update median {r['scan_ms_median']:.2f} ms ({r['fixes']:.0f} fixes, "
            f"{r['refused']:.0f} refused, {r['sim_seconds']:.0f} s simulated)"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
