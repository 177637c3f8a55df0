"""What the robot perceives of an operator's literals: the experiment's "state before/after".

An Object-Action Complex's experiment stores the symbolic state before a run, the state
its effects predict and the state perceived afterwards (dissertation §6.6). Here each
kitchen predicate has a small observer over the robot's memory (what perception wrote,
never ground truth): distances for ``robotAt``/``objectAt``, attachments for ``inHand``/
``handEmpty``, told relations for ``open``, ``contains``, ``mixed`` and ``cleaned``, and
prior knowledge for the static ``hasHand``, ``graspable`` and ``behind``. Observers are
registered by predicate name in :data:`LITERAL_OBSERVERS`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence

from knowledge.errors import UnknownEntity
from skills.interface import RobotInterface

__all__ = [
    "AT_LANDMARK_DISTANCE",
    "LITERAL_OBSERVERS",
    "atoms_of",
    "ground",
    "observe_atom",
    "observe_literals",
    "register_literal_observer",
]

#: a base closer than this to a landmark counts as standing there [m]
AT_LANDMARK_DISTANCE = 0.15

AtomObserver = Callable[[RobotInterface, Sequence[str]], bool | None]

_ATOM = re.compile(r"\(\s*([A-Za-z][\w-]*)((?:\s+[?\w-]+)*)\s*\)")


def ground(text: str, binding: Mapping[str, str]) -> str:
    """Replace every variable (``?o``) in ``text`` by its constant."""
    return re.sub(r"\?[\w-]+", lambda m: binding.get(m.group(0), m.group(0)), text)


def atoms_of(text: str) -> list[tuple[str, tuple[str, ...]]]:
    """The atoms ``(pred a b)`` of a PDDL text whose arguments are all constants, in order, once each."""
    out: list[tuple[str, tuple[str, ...]]] = []
    for m in _ATOM.finditer(text):
        pred, args = m.group(1), tuple(m.group(2).split())
        if pred in ("and", "or", "not", "imply", "forall", "exists", "when"):
            continue
        if any(a.startswith("?") for a in args) or (pred, args) in out:
            continue
        out.append((pred, args))
    return out


def _robot_at(robot: RobotInterface, args: Sequence[str]) -> bool:
    node = robot.memory.prior.navigation.node(args[1])
    x, y, _ = robot.base_pose()
    return math.hypot(node.x - x, node.y - y) < AT_LANDMARK_DISTANCE


def _object_at(robot: RobotInterface, args: Sequence[str]) -> bool | None:
    working = robot.memory.working
    if not working.has_object(args[0]):
        return False
    obj = working.object(args[0])
    if obj.attached_to is not None:
        return False
    region = robot.memory.prior.navigation.node(args[1]).region
    if region is None:
        return None
    return bool(region.contains(tuple(float(v) for v in obj.pose.position)))


def _in_hand(robot: RobotInterface, args: Sequence[str]) -> bool:
    working = robot.memory.working
    if not working.has_object(args[0]):
        return False
    held = working.object(args[0]).attached_to == args[1]
    if args[1] in robot.hands:
        return held and robot.gripper(args[1]).holding
    return held


def _hand_empty(robot: RobotInterface, args: Sequence[str]) -> bool:
    if args[0] in robot.hands:
        return not robot.gripper(args[0]).holding
    return not robot.memory.working.attached_to(args[0])


def _has_hand(robot: RobotInterface, args: Sequence[str]) -> bool:
    try:
        return robot.memory.working.hand_owner(args[1]) == args[0]
    except UnknownEntity:  # no agent has that hand
        return False


def _graspable(robot: RobotInterface, args: Sequence[str]) -> bool:
    working, models = robot.memory.working, robot.memory.prior.object_models
    if not working.has_object(args[0]):
        return False
    return models.grasp(working.object(args[0]).class_name, args[1]) is not None


def _behind(robot: RobotInterface, args: Sequence[str]) -> bool:
    loc = robot.memory.scenario.world.location(args[0])
    return getattr(loc, "behind", None) == args[1]


def _told(predicate: str) -> AtomObserver:
    def observe(robot: RobotInterface, args: Sequence[str]) -> bool | None:
        return robot.memory.working.holds(predicate, tuple(args))

    return observe


#: predicate -> observer(robot, args) returning True, False or None (unknown)
LITERAL_OBSERVERS: dict[str, AtomObserver] = {
    "robotAt": _robot_at,
    "objectAt": _object_at,
    "inHand": _in_hand,
    "handEmpty": _hand_empty,
    "hasHand": _has_hand,
    "graspable": _graspable,
    "behind": _behind,
    "open": _told("open"),
    "contains": _told("contains"),
    "mixed": _told("mixed"),
    "cleaned": _told("cleaned"),
}


def register_literal_observer(predicate: str, observer: AtomObserver) -> None:
    """Add (or replace) how a predicate is observed."""
    LITERAL_OBSERVERS[predicate] = observer


def observe_atom(robot: RobotInterface, predicate: str, args: Sequence[str]) -> bool | None:
    """Whether the robot perceives ``(predicate args)``; None when it cannot tell."""
    observer = LITERAL_OBSERVERS.get(predicate)
    return None if observer is None else observer(robot, args)


def observe_literals(robot: RobotInterface, atoms: Iterable[tuple[str, tuple[str, ...]]]) -> tuple[str, ...]:
    """Ground literals as perceived: ``(p a)`` when it holds, ``(not (p a))`` when it does not."""
    out = []
    for pred, args in atoms:
        value = observe_atom(robot, pred, args)
        if value is None:
            continue
        atom = f"({' '.join((pred, *args))})"
        out.append(atom if value else f"(not {atom})")
    return tuple(out)
