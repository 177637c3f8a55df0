"""Fault injection by name and time or trigger, each act logged as the injector's or the human's.

A fault is a :class:`FaultSpec`: a registered name (:data:`FAULTS`), its parameters, and
when it fires — at a simulated time, or on a registered trigger (:data:`TRIGGERS`, e.g.
``robot_near`` a location, ``grasped`` an object). The :class:`FaultInjector` checks its
schedule on a world ticker and fires each fault once. Faults act through the same
channels as the world itself (the human, the perception's fault switches, the robot's
actuators); the world's event log says who did it, never the robot.

Text form for the command line (``--inject``): ``NAME[:key=value,...][@TIME|@trigger=arg]``,
for example ``drop_held@12``, ``human_moves_object:object=green_cup,to=counter@robot_near=dining_table``.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from sim.errors import FaultError
from sim.robot import HANDS
from sim.world import KitchenWorld

__all__ = [
    "FAULTS",
    "REMOVED_POSITION",
    "TRIGGERS",
    "FaultInjector",
    "FaultSpec",
    "format_fault",
    "parse_fault",
    "register_fault",
    "register_trigger",
]

logger = logging.getLogger(__name__)

#: Where a removed object is put: far outside the kitchen, on the floor.
REMOVED_POSITION = (30.0, 30.0)

FaultAct = Callable[["FaultInjector", Mapping[str, str]], None]
Trigger = Callable[["FaultInjector", str], bool]

FAULTS: dict[str, tuple[FaultAct, tuple[str, ...]]] = {}
TRIGGERS: dict[str, Trigger] = {}


def register_fault(name: str, params: tuple[str, ...] = ()) -> Callable[[FaultAct], FaultAct]:
    """Register a fault under ``name`` with its parameter names (decorator)."""

    def deco(fn: FaultAct) -> FaultAct:
        FAULTS[name] = (fn, params)
        return fn

    return deco


def register_trigger(name: str) -> Callable[[Trigger], Trigger]:
    """Register a trigger condition under ``name`` (decorator); it gets the trigger's argument."""

    def deco(fn: Trigger) -> Trigger:
        TRIGGERS[name] = fn
        return fn

    return deco


@dataclass(frozen=True)
class FaultSpec:
    """One fault to inject: ``name``, ``params``, and ``at`` (sim time) or ``trigger`` (+ ``trigger_arg``)."""

    name: str
    params: Mapping[str, str] = field(default_factory=dict)
    at: float | None = None
    trigger: str | None = None
    trigger_arg: str = ""

    def __post_init__(self) -> None:
        if self.name not in FAULTS:
            raise FaultError(_unknown("fault", self.name, FAULTS))
        _, allowed = FAULTS[self.name]
        for key in self.params:
            if key not in allowed:
                raise FaultError(
                    f"fault {self.name!r}: unknown parameter {key!r}; valid: {', '.join(allowed) or 'none'}"
                )
        if self.trigger is not None and self.trigger not in TRIGGERS:
            raise FaultError(_unknown("trigger", self.trigger, TRIGGERS))
        if self.at is not None and (not math.isfinite(self.at) or self.at < 0):
            raise FaultError(f"fault {self.name!r}: time {self.at} must be a finite time >= 0 [s]")


def _unknown(kind: str, name: str, known: Mapping[str, Any]) -> str:
    from knowledge.errors import close_matches

    hint = close_matches(name, known)
    extra = f"; did you mean {', '.join(repr(h) for h in hint)}?" if hint else ""
    return f"unknown {kind} {name!r}{extra} (known: {', '.join(sorted(known))})"


def parse_fault(text: str) -> FaultSpec:
    """Parse ``NAME[:k=v,...][@TIME|@trigger=arg]`` into a :class:`FaultSpec` (no evaluation of code).

    Without ``@`` the fault is due at time 0. Raises :class:`FaultError` naming ``text``.
    """
    head, _, when = text.partition("@")
    name, _, args = head.partition(":")
    params: dict[str, str] = {}
    for item in filter(None, (a.strip() for a in args.split(","))):
        key, eq, value = item.partition("=")
        if not eq or not key.strip():
            raise FaultError(f"fault {text!r}: parameter {item!r} must be key=value")
        params[key.strip()] = value.strip()
    at: float | None = None
    trigger: str | None = None
    arg = ""
    when = when.strip()
    if when:
        tname, _, targ = when.partition("=")
        try:
            at = float(when)
        except ValueError:
            trigger, arg = tname.strip(), targ.strip()
    else:
        at = 0.0
    try:
        return FaultSpec(name.strip(), params, at, trigger, arg)
    except FaultError as exc:
        raise FaultError(f"{exc} (in fault {text!r})") from None


def format_fault(spec: FaultSpec) -> str:
    """The text form of ``spec``, which :func:`parse_fault` reads back to an equal spec.

    A spec with a trigger is written with it (``@trigger=arg``), else with its time; one
    with neither is written bare (read back as due at time 0). Raises :class:`FaultError`
    for a value the text form cannot carry (``,`` or ``@`` in a parameter value, spaces
    around a value).
    """
    for key, value in spec.params.items():
        if value != value.strip() or "," in value or "@" in value:
            raise FaultError(f"fault {spec.name!r}: parameter {key}={value!r} has no text form")
    if spec.trigger_arg != spec.trigger_arg.strip():
        raise FaultError(f"fault {spec.name!r}: trigger argument {spec.trigger_arg!r} has no text form")
    text = spec.name
    if spec.params:
        text += ":" + ",".join(f"{k}={v}" for k, v in spec.params.items())
    if spec.trigger is not None:
        text += f"@{spec.trigger}={spec.trigger_arg}" if spec.trigger_arg else f"@{spec.trigger}"
    elif spec.at is not None:
        text += f"@{spec.at!r}"
    return text


class FaultInjector:
    """Fires scheduled faults on a world ticker; needs the parts the faults act through."""

    def __init__(
        self,
        world: KitchenWorld,
        *,
        control: Any = None,
        perception: Any = None,
        human: Any = None,
        period: float = 0.05,
    ) -> None:
        self.world = world
        self.control = control
        self.perception = perception
        self.human = human
        self.pending: list[FaultSpec] = []
        self.fired: list[tuple[float, FaultSpec]] = []
        self._period = period
        self._remove = world.add_ticker(self._tick, period, "faults")

    def reattach(self) -> None:
        """Register the ticker again after :meth:`KitchenWorld.reset`."""
        self._remove = self.world.add_ticker(self._tick, self._period, "faults")

    def schedule(self, fault: FaultSpec | str) -> FaultSpec:
        """Add a fault (a spec or its text form) to the schedule; it fires once, on the first
        world tick at or after its time, or on which its trigger holds.

        Raises :class:`FaultError` for a spec that could never fire or a trigger argument
        the world does not know (``robot_near=nowhere``).
        """
        spec = parse_fault(fault) if isinstance(fault, str) else fault
        if spec.at is None and spec.trigger is None:
            raise FaultError(f"fault {spec.name!r} has neither a time nor a trigger: it would never fire")
        if spec.trigger is not None:
            TRIGGERS[spec.trigger](self, spec.trigger_arg)  # a bad argument fails now, not mid-run
        self.pending.append(spec)
        return spec

    def fire(self, fault: FaultSpec | str) -> None:
        """Inject a fault now."""
        spec = parse_fault(fault) if isinstance(fault, str) else fault
        act, _ = FAULTS[spec.name]
        act(self, spec.params)
        self.fired.append((self.world.time, spec))

    def _tick(self, world: KitchenWorld) -> None:
        for spec in list(self.pending):
            due = (spec.at is not None and world.time >= spec.at) or (
                spec.trigger is not None and TRIGGERS[spec.trigger](self, spec.trigger_arg)
            )
            if due:
                self.pending.remove(spec)
                self.fire(spec)

    def need(self, part: str, fault: str) -> Any:
        """The named part (``control``, ``perception``, ``human``), or a FaultError saying what is missing."""
        value = getattr(self, part)
        if value is None:
            raise FaultError(f"fault {fault!r} needs the simulation's {part}; pass {part}= to FaultInjector")
        return value


# -- triggers -------------------------------------------------------------------------------


@register_trigger("robot_near")
def _robot_near(inj: FaultInjector, arg: str) -> bool:
    """The robot base is within 0.8 m of landmark (or placement) ``arg``."""
    loc = inj.world.world.location(arg) if arg in {x.name for x in inj.world.world.locations} else None
    if loc is None:
        raise FaultError(_unknown("location", arg, {x.name: x for x in inj.world.world.locations}))
    if loc.stand_at is not None:
        tx, ty = loc.stand_at[0], loc.stand_at[1]
    else:
        region = inj.world.region(arg)
        tx, ty = region.center[0], region.center[1]
    q = inj.world.data.qpos
    bx, by = q[inj.world.joint_qpos_adr("base_x")], q[inj.world.joint_qpos_adr("base_y")]
    return math.hypot(bx - tx, by - ty) < 0.8


@register_trigger("grasped")
def _grasped(inj: FaultInjector, arg: str) -> bool:
    """A robot hand holds object ``arg`` (or any object when ``arg`` is empty)."""
    from sim.ground_truth import ground_truth

    truth = ground_truth(inj.world).objects
    if arg and arg not in truth:
        raise FaultError(_unknown("object", arg, truth))
    return any(o.held_by in HANDS and (not arg or n == arg) for n, o in truth.items())


# -- faults ---------------------------------------------------------------------------------


@register_fault("drop_held", ("hand",))
def _drop_held(inj: FaultInjector, params: Mapping[str, str]) -> None:
    """The held object drops: the gripper opens against the robot's command."""
    from sim.ground_truth import ground_truth

    control = inj.need("control", "drop_held")
    hands = [params["hand"]] if "hand" in params else list(HANDS)
    truth = ground_truth(inj.world).objects
    for hand in hands:
        held = [n for n, o in truth.items() if o.held_by == hand]
        if held or "hand" in params:
            control.force_open(hand)
            inj.world.record("injector", "drop_held", hand=hand, objects=held)


@register_fault("human_moves_object", ("object", "to"))
def _human_moves(inj: FaultInjector, params: Mapping[str, str]) -> None:
    """The human puts an object somewhere else."""
    human = inj.need("human", "human_moves_object")
    if "object" not in params or "to" not in params:
        raise FaultError("fault 'human_moves_object' needs object=NAME and to=LOCATION")
    human.move_object(params["object"], params["to"])


@register_fault("remove_object", ("object",))
def _remove(inj: FaultInjector, params: Mapping[str, str]) -> None:
    """An object disappears from the kitchen (taken away before the robot gets to it)."""
    if "object" not in params:
        raise FaultError("fault 'remove_object' needs object=NAME")
    name = params["object"]
    info = inj.world.object_info(name)
    x, y = REMOVED_POSITION
    index = sorted(inj.world.objects).index(name)
    inj.world.set_object_pose(
        name, (x + 0.5 * index, y, info.geometry.rest_half_height() + 0.001), info.geometry.place_quat
    )
    inj.world.record("injector", "remove_object", object=name)


@register_fault("human_closes_door", ("door",))
def _close_door(inj: FaultInjector, params: Mapping[str, str]) -> None:
    """The human shuts a door (default: the first door of the scene)."""
    human = inj.need("human", "human_closes_door")
    door = params.get("door") or next(iter(inj.world.doors), "")
    human.close_door(door)


@register_fault("camera_blind", ("seconds",))
def _blind(inj: FaultInjector, params: Mapping[str, str]) -> None:
    """The head camera sees nothing for ``seconds`` (default 5)."""
    perception = inj.need("perception", "camera_blind")
    try:
        seconds = float(params.get("seconds", "5"))
    except ValueError:
        raise FaultError(f"fault 'camera_blind': seconds={params['seconds']!r} is not a number") from None
    perception.blind(seconds)
    inj.world.record("injector", "camera_blind", seconds=seconds)


@register_fault("perception_miss", ("object",))
def _miss(inj: FaultInjector, params: Mapping[str, str]) -> None:
    """The next look misses ``object`` (or everything)."""
    perception = inj.need("perception", "perception_miss")
    name = params.get("object")
    if name is not None:
        inj.world.object_info(name)
    perception.miss_next(name)
    inj.world.record("injector", "perception_miss", object=name)


@register_fault("joint_stuck", ("joint",))
def _stuck(inj: FaultInjector, params: Mapping[str, str]) -> None:
    """An arm joint stops responding (default: left_elbow)."""
    control = inj.need("control", "joint_stuck")
    joint = params.get("joint", "left_elbow")
    control.block_joint(joint)
    inj.world.record("injector", "joint_stuck", joint=joint)
