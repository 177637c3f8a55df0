"""The robot's body sensors, read from ``mjData.sensordata`` with the noise of real ones.

These are the readings the robot's side may use about its own body and what it touches
(sim/robot.py declares the sensors in the model): an encoder on every arm, head and
finger joint, the force of each gripper's motor, a touch sensor on each finger pad (the
normal force of whatever touches the pad: the held object, the table, the other pad) and
a 6-axis force/torque sensor between each wrist and its hand. Nothing here looks at
contact lists, body names or the simulator's object list: a gripper knows *that* its pads
press on something and how much its wrist carries, never *what* it holds.

Noise (documented in the README's table of senses; :class:`SensorNoise`):

- joint encoders: Gaussian, 1e-4 rad (a 16-bit absolute encoder's resolution);
- finger encoders: 1e-4 m per finger;
- pad touch: Gaussian 0.1 N, never below zero;
- wrist force: Gaussian 0.06 N per axis (about a mini 6-axis sensor's resolution), plus a
  constant bias per axis drawn once (up to 0.3 N) that only a tare removes; torque
  0.003 N m per axis, bias up to 0.01 N m.

The force/torque sensor measures what the wrist holds up: the hand's own weight (the
robot knows its hand's mass, :func:`hand_mass`), plus what the hand carries or pushes.
:meth:`RobotSensors.tare_wrist` zeroes the bias with the hand known empty and still;
:meth:`RobotSensors.wrist_load` then gives the external force on the hand in the world
frame, so a held object of mass m reads about ``(0, 0, -m g)`` once the arm is still.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from knowledge.geometry import FloatArray
from sim.errors import SimError, UnknownSimEntity
from sim.robot import (
    HANDS,
    finger_joint_names,
    grip_force_sensor_name,
    joint_encoder_name,
    pad_touch_name,
    wrist_sensor_names,
)
from sim.world import KitchenWorld

__all__ = ["GRAVITY", "GripSense", "RobotSensors", "SensorNoise", "grip_empty", "grip_holds", "hand_mass"]

#: [m/s^2] standard gravity, the robot's own constant (the model's gravity is the world's)
GRAVITY = 9.81


@dataclass(frozen=True)
class SensorNoise:
    """Noise of the body sensors (standard deviations; biases are uniform in ± the bound)."""

    encoder: float = 1e-4  #: [rad] joint encoder
    finger: float = 1e-4  #: [m] each finger's encoder
    touch: float = 0.1  #: [N] pad touch sensor
    wrist_force: float = 0.06  #: [N] per axis
    wrist_torque: float = 0.003  #: [N m] per axis
    wrist_force_bias: float = 0.3  #: [N] bound of the constant bias per axis
    wrist_torque_bias: float = 0.01  #: [N m] bound of the constant bias per axis

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if not (value >= 0.0 and np.isfinite(value)):
                raise SimError(f"sensor noise {name} must be a finite number >= 0, got {value!r}")


@dataclass(frozen=True)
class GripSense:
    """What a gripper's own sensors say at one instant (no identity of anything held)."""

    hand: str
    opening: float  #: [m] gap between the fingers, from the finger encoders
    closing: bool  #: the robot commands the fingers closed (its own command)
    command: float  #: [N] the squeezing force commanded (0 when opening)
    motor_force: float  #: [N] the force the finger motor exerts (its sensor)
    pads: tuple[float, float]  #: [N] each pad's touch reading


def grip_holds(sense: GripSense, *, min_opening: float, min_touch: float) -> bool:
    """Whether a gripper holds something, from its readings alone.

    It does when it is commanded closed, its fingers stopped at least ``min_opening`` apart
    (closed on nothing, the pads meet at a gap of about zero) and both pads press on
    something with at least ``min_touch``: one pad against a table edge is not a grip.
    """
    return (
        sense.closing
        and sense.opening >= min_opening
        and sense.pads[0] >= min_touch
        and sense.pads[1] >= min_touch
    )


def grip_empty(sense: GripSense, *, min_opening: float, min_touch: float) -> bool:
    """Whether a gripper's readings show that it holds nothing.

    They do when it is commanded open, when its fingers closed to about zero gap, or when
    neither pad presses on anything. A closed gripper whose fingers stopped apart with only
    one pad pressed is neither holding (:func:`grip_holds`) nor empty: what it held may
    still be between the fingers, pushed against a surface by one of them. Memory lets go
    of what a hand holds only on this evidence.
    """
    return (
        not sense.closing
        or sense.opening < min_opening
        or (sense.pads[0] < min_touch and sense.pads[1] < min_touch)
    )


def hand_mass(world: KitchenWorld, hand: str) -> float:
    """[kg] the mass of ``hand`` (palm and fingers): the robot's own design data."""
    if hand not in HANDS:
        raise UnknownSimEntity(hand, "robot hand", HANDS)
    body = int(mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, hand))
    return float(world.model.body_subtreemass[body])


class RobotSensors:
    """Readings of the robot's declared sensors, with noise drawn from ``rng``.

    Args:
        world: the compiled world whose model declares the sensors.
        noise: the sensors' noise.
        rng: the generator of the noise (its own stream: reading a sensor must not change
            what perception or the world draw).
        noiseless: read the sensors as they are, without noise (the low-level controller's
            servo loops and the world's actors use this).
    """

    def __init__(
        self,
        world: KitchenWorld,
        noise: SensorNoise | None = None,
        rng: np.random.Generator | None = None,
        *,
        noiseless: bool = False,
    ) -> None:
        self.world = world
        self.noise = SensorNoise() if noiseless or noise is None else noise
        self._noiseless = noiseless
        self.rng = rng if rng is not None else np.random.default_rng(0)
        m = world.model
        self._adr: dict[str, tuple[int, int]] = {}
        for i in range(m.nsensor):
            self._adr[m.sensor(i).name] = (int(m.sensor_adr[i]), int(m.sensor_dim[i]))
        self._ft_site = {h: self._site(f"{h}_ft") for h in HANDS}
        self._hand_weight = {h: hand_mass(world, h) * GRAVITY for h in HANDS}
        n = self.noise
        self._force_bias = {h: self._bias(n.wrist_force_bias) for h in HANDS}
        self._torque_bias = {h: self._bias(n.wrist_torque_bias) for h in HANDS}
        self._tare: dict[str, tuple[FloatArray, FloatArray]] = {}

    def _site(self, name: str) -> int:
        sid = int(mujoco.mj_name2id(self.world.model, mujoco.mjtObj.mjOBJ_SITE, name))
        if sid < 0:
            raise SimError(f"no site named {name!r} in the model: the robot's sensors are missing")
        return sid

    def _bias(self, bound: float) -> FloatArray:
        if self._noiseless or bound == 0.0:
            return np.zeros(3)
        return self.rng.uniform(-bound, bound, 3)

    def _raw(self, name: str) -> FloatArray:
        try:
            adr, dim = self._adr[name]
        except KeyError:
            raise SimError(f"no sensor named {name!r} in the model") from None
        return np.array(self.world.data.sensordata[adr : adr + dim], dtype=float)

    def _noisy(self, value: FloatArray, sigma: float) -> FloatArray:
        if self._noiseless or sigma == 0.0:
            return value
        return value + self.rng.normal(0.0, sigma, value.shape)

    # -- joints ------------------------------------------------------------------------------
    def joint(self, joint: str) -> float:
        """[rad] or [m] one joint's encoder reading."""
        sigma = self.noise.finger if "finger" in joint else self.noise.encoder
        return float(self._noisy(self._raw(joint_encoder_name(joint)), sigma)[0])

    def joints(self, names: tuple[str, ...] | list[str]) -> dict[str, float]:
        """Encoder readings of several joints, by name."""
        return {name: self.joint(name) for name in names}

    # -- grippers ------------------------------------------------------------------------------
    def grip(self, hand: str) -> GripSense:
        """The gripper's readings: finger gap, command, motor force and the two pads' touch."""
        self._check(hand)
        a, b = finger_joint_names(hand)
        act = self.world.actuator_id(f"{hand}_grip")
        command = float(self.world.data.ctrl[act])  # the robot's own command, not a measurement
        pads = tuple(
            max(0.0, float(self._noisy(self._raw(pad_touch_name(f)), self.noise.touch)[0])) for f in (a, b)
        )
        return GripSense(
            hand,
            self.joint(a) + self.joint(b),
            command < 0.0,
            -command if command < 0.0 else 0.0,
            abs(float(self._raw(grip_force_sensor_name(hand))[0])),
            (pads[0], pads[1]),
        )

    # -- wrist force/torque ------------------------------------------------------------------------
    def wrist_raw(self, hand: str) -> tuple[FloatArray, FloatArray]:
        """The force [N] and torque [N m] the wrist exerts on the hand, in the sensor's frame, with
        noise and the sensor's bias (not tared)."""
        self._check(hand)
        fname, tname = wrist_sensor_names(hand)
        n = self.noise
        force = self._noisy(self._raw(fname), n.wrist_force) + self._force_bias[hand]
        torque = self._noisy(self._raw(tname), n.wrist_torque) + self._torque_bias[hand]
        return force, torque

    def _sensor_rotation(self, hand: str) -> FloatArray:
        """The sensor's orientation in the world: forward kinematics of the arm (its encoders)."""
        return np.array(self.world.data.site_xmat[self._ft_site[hand]]).reshape(3, 3)

    def tare_wrist(self, hand: str, samples: int = 100) -> None:
        """Zero the wrist sensor's bias now: the caller knows the hand is empty and still.

        What the sensor reads beyond the hand's own weight (in the sensor's frame), averaged
        over ``samples`` readings (the sensor's 1 kHz stream over a tenth of a second: one
        reading's noise would stay in every weight after it), is taken as its bias from now on.
        """
        if samples < 1:
            raise SimError(f"a tare needs at least one reading, got {samples}")
        readings = [self.wrist_raw(hand) for _ in range(samples)]
        force = np.mean([f for f, _ in readings], axis=0)
        torque = np.mean([t for _, t in readings], axis=0)
        rot = self._sensor_rotation(hand)
        own = rot.T @ np.array([0.0, 0.0, self._hand_weight[hand]])
        self._tare[hand] = (force - own, torque)

    def tared(self, hand: str) -> bool:
        """Whether the wrist sensor of ``hand`` was tared."""
        return hand in self._tare

    def wrist_load(self, hand: str) -> tuple[FloatArray, FloatArray]:
        """The external force [N] and torque [N m] on the hand, in the world frame.

        The hand's own weight and the bias found by the last :meth:`tare_wrist` are taken
        off; a hand holding an object of mass m still reads about ``(0, 0, -m g)``. Before
        any tare the sensor's bias stays in the reading.
        """
        force, torque = self.wrist_raw(hand)
        fb, tb = self._tare.get(hand, (np.zeros(3), np.zeros(3)))
        rot = self._sensor_rotation(hand)
        f_world = rot @ (force - fb) - np.array([0.0, 0.0, self._hand_weight[hand]])
        # the sensor reads what the wrist exerts on the hand; the load on the hand is its opposite
        return -f_world, -(rot @ (torque - tb))

    def _check(self, hand: str) -> None:
        if hand not in HANDS:
            raise UnknownSimEntity(hand, "robot hand", HANDS)
