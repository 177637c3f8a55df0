"""The working memory's state and the rules every change to it follows.

:class:`MemoryCore` holds the three copy-on-write dictionaries (objects, agents,
relations), the attachment links, the lock and the subscribers; it answers reads and
snapshots and gives the changing methods (:mod:`knowledge.working.perceiving`,
:mod:`knowledge.working.memory`) their primitives: validate, build a new record, swap it
in, record the change, notify after the lock is released. The design is described in
:mod:`knowledge.working.memory`.
"""

from __future__ import annotations

import collections
import logging
import math
import threading
from collections.abc import Callable, Sequence
from types import MappingProxyType
from typing import Any

import numpy as np

from knowledge.errors import DuplicateInstance, UnknownEntity
from knowledge.geometry import Pose, check_covariance
from knowledge.working.association import colour_of_name
from knowledge.working.checks import (
    check_motion_model,
    check_optional_text,
    check_pose,
    check_priority,
    check_track,
    check_unit,
    is_number,
)
from knowledge.working.config import WorkingMemoryConfig
from knowledge.working.errors import InvalidAttachment, InvalidValue, TimeWentBackwards
from knowledge.working.fusion import (
    Quat,
    Sym3,
    Vec3,
    mahalanobis2,
    predict_static,
    sym_from_matrix,
    sym_isotropic,
    sym_to_matrix,
)
from knowledge.working.instances import (
    AgentInstance,
    MemoryChange,
    MotionModel,
    ObjectInstance,
    Relation,
    Track,
)
from knowledge.working.snapshot import RelationKey, WorkingMemorySnapshot
from knowledge.working.transforms import Transform, compose, relative

__all__ = ["AGENT_KINDS", "MemoryCore", "Subscriber"]

logger = logging.getLogger(__name__)


Subscriber = Callable[[MemoryChange], None]


#: The agent kinds the memory accepts.
AGENT_KINDS = ("robot", "human")


#: How many subscriber failures :attr:`WorkingMemory.subscriber_errors` keeps.
_MAX_SUBSCRIBER_ERRORS = 100


def pose_from(position: Vec3, orientation: Quat) -> Pose:
    """A read-only :class:`Pose` from values the memory computed (already valid)."""
    p = np.array(position, dtype=np.float64)
    q = np.array(orientation, dtype=np.float64)
    p.setflags(write=False)
    q.setflags(write=False)
    return Pose(p, q)


def transform_of(pose: Pose) -> Transform:
    p = pose.position.tolist()
    q = pose.orientation.tolist()
    return Transform((p[0], p[1], p[2]), (q[0], q[1], q[2], q[3]))


def relation_text(key: RelationKey) -> str:
    return f"{key[0]}({', '.join(key[1])})"


class MemoryCore:
    """The state of a working memory, its reads, and the primitives its changes are made of."""

    def __init__(
        self,
        classes: Callable[[str], str],
        config: WorkingMemoryConfig | None = None,
        is_a: Callable[[str, str], bool] | None = None,
    ) -> None:
        self._classes = classes
        self._is_a: Callable[[str, str], bool] = is_a if is_a is not None else (lambda a, b: a == b)
        # tentative instance -> (looks it was detected in, looks it should have been seen in,
        # time of its first sighting): the k-of-n confirmation of a new track
        self._tentative: dict[str, tuple[int, int, float]] = {}
        # instance -> when a sighting last found it moved (restarted or pulled far): it may
        # still be moving, and is re-identified like one not seen for a while
        self._moving: dict[str, float] = {}
        self._config = config if config is not None else WorkingMemoryConfig()
        self._lock = threading.RLock()
        self._time = 0.0
        self._revision = 0
        self._objects: dict[str, ObjectInstance] = {}
        self._agents: dict[str, AgentInstance] = {}
        self._relations: dict[RelationKey, Relation] = {}
        self._relations_tuple: tuple[Relation, ...] | None = ()
        self._shared = False
        self._last_snapshot: WorkingMemorySnapshot | None = None
        self._hands: dict[str, str] = {}  # hand name -> agent name
        self._relative: dict[str, Transform] = {}  # attached object -> its pose in the holder's frame
        self._dependants: dict[str, dict[str, None]] = {}  # holder -> attached objects (ordered set)
        self._subscribers: tuple[Subscriber, ...] = ()
        self._pending: list[MemoryChange] = []
        self._subscriber_errors: collections.deque[tuple[MemoryChange, BaseException]] = collections.deque(
            maxlen=_MAX_SUBSCRIBER_ERRORS
        )

    @property
    def time(self) -> float:
        """The memory's clock [s]: the latest time any update carried."""
        return self._time

    @property
    def config(self) -> WorkingMemoryConfig:
        """The rates and thresholds in use."""
        return self._config

    @property
    def revision(self) -> int:
        """Number of changes so far (each notified change counts one)."""
        return self._revision

    @property
    def subscriber_errors(self) -> tuple[tuple[MemoryChange, BaseException], ...]:
        """The latest subscriber failures (change, exception), oldest first, at most 100."""
        return tuple(self._subscriber_errors)

    def object(self, name: str) -> ObjectInstance:
        """The object instance ``name``; :class:`UnknownEntity` (with close matches) if absent."""
        obj = self._objects.get(name)
        if obj is None:
            raise UnknownEntity(name, "object instance", self._objects.keys())
        return obj

    def has_object(self, name: str) -> bool:
        """Whether an object instance ``name`` is in memory."""
        return name in self._objects

    def agent(self, name: str) -> AgentInstance:
        """The agent ``name``; :class:`UnknownEntity` (with close matches) if absent."""
        agent = self._agents.get(name)
        if agent is None:
            raise UnknownEntity(name, "agent", self._agents.keys())
        return agent

    def objects(self) -> tuple[ObjectInstance, ...]:
        """All object instances, in the order they were added."""
        with self._lock:
            return tuple(self._objects.values())

    def agents(self) -> tuple[AgentInstance, ...]:
        """All agents, in the order they were added."""
        with self._lock:
            return tuple(self._agents.values())

    def relations(self) -> tuple[Relation, ...]:
        """All told relations, in the order first told."""
        with self._lock:
            return self._relations_view()

    def holds(self, predicate: str, args: Sequence[str]) -> bool | None:
        """The told value of ``predicate(args)``, or ``None`` if nothing was told."""
        rel = self._relations.get((predicate, tuple(args)))
        return None if rel is None else rel.value

    def hand_owner(self, hand: str) -> str:
        """The agent that has the hand ``hand``; :class:`UnknownEntity` if no agent has it."""
        owner = self._hands.get(hand)
        if owner is None:
            raise UnknownEntity(hand, "hand", self._hands.keys())
        return owner

    def attached_to(self, holder: str) -> tuple[str, ...]:
        """Names of the objects attached directly to ``holder``."""
        with self._lock:
            return tuple(self._dependants.get(holder, ()))

    def snapshot(self) -> WorkingMemorySnapshot:
        """A consistent read-only copy of the whole memory, in O(1).

        Two snapshots taken with no change in between are the same object.
        """
        with self._lock:
            last = self._last_snapshot
            if last is not None and last.revision == self._revision and last.time == self._time:
                return last
            self._shared = True
            snap = WorkingMemorySnapshot(
                time=self._time,
                objects=MappingProxyType(self._objects),
                agents=MappingProxyType(self._agents),
                relations=self._relations_view(),
                revision=self._revision,
                relation_index=MappingProxyType(self._relations),
            )
            self._last_snapshot = snap
            return snap

    def subscribe(self, callback: Subscriber) -> Callable[[], None]:
        """Call ``callback(change)`` after every change; returns a function that unsubscribes.

        Callbacks run in the thread that made the change, after it is complete and with no
        lock held. An exception from a callback is logged and kept in
        :attr:`subscriber_errors`; it does not undo the change or stop other callbacks.
        """
        if not callable(callback):
            raise InvalidValue(
                f"subscribe: {callback!r} is not callable; pass a function taking a MemoryChange"
            )
        with self._lock:
            self._subscribers = (*self._subscribers, callback)

        def unsubscribe() -> None:
            with self._lock:
                subs = list(self._subscribers)
                if callback in subs:
                    subs.remove(callback)
                    self._subscribers = tuple(subs)

        return unsubscribe

    def _name_taken(self, name: str) -> bool:
        return name in self._objects or name in self._agents or name in self._hands

    def _relations_view(self) -> tuple[Relation, ...]:
        if self._relations_tuple is None:
            self._relations_tuple = tuple(self._relations.values())
        return self._relations_tuple

    def _own(self) -> None:
        """Copy the dictionaries a snapshot shares before changing them (copy-on-write)."""
        if self._shared:
            self._objects = dict(self._objects)
            self._agents = dict(self._agents)
            self._relations = dict(self._relations)
            self._shared = False

    def _put_object(self, obj: ObjectInstance) -> None:
        if self._shared:
            self._own()
        self._objects[obj.name] = obj

    def _put_agent(self, agent: AgentInstance) -> None:
        if self._shared:
            self._own()
        self._agents[agent.name] = agent

    def _record(self, kind: str, name: str, time: float, args: tuple[str, ...] = ()) -> None:
        self._revision += 1
        if self._subscribers:
            self._pending.append(MemoryChange(kind, name, time, args))

    def _take_pending(self) -> list[MemoryChange]:
        changes = self._pending
        if changes:
            self._pending = []
        return changes

    def _dispatch(self, changes: list[MemoryChange]) -> None:
        subscribers = self._subscribers
        for change in changes:
            for callback in subscribers:
                try:
                    callback(change)
                except Exception as exc:  # a faulty observer must not break perception
                    logger.exception("working-memory subscriber %r failed on %s", callback, change)
                    self._subscriber_errors.append((change, exc))

    def _moved(
        self, obj: ObjectInstance, mean: Vec3, cov6: Sym3, z: Vec3, r: float, confidence: float
    ) -> bool:
        """Whether a localization says the object was moved rather than measured noisily."""
        cfg = self._config
        if obj.attached_to is not None or obj.motion_model is not MotionModel.STATIC:
            return False
        if confidence < cfg.jump_confidence or math.dist(mean, z) <= cfg.jump_distance:
            return False
        return mahalanobis2(mean, cov6, z, r) > cfg.jump_gate

    def _predict(self, cov6: Sym3, dt: float) -> Sym3:
        cfg = self._config
        return predict_static(cov6, dt, cfg.static_process_noise, cfg.max_position_variance)

    def _build(self, obj: ObjectInstance, **changes: Any) -> ObjectInstance:
        fields: dict[str, Any] = {
            "name": obj.name,
            "class_name": obj.class_name,
            "pose": obj.pose,
            "covariance": obj.covariance,
            "existence": obj.existence,
            "motion_model": obj.motion_model,
            "attached_to": obj.attached_to,
            "priority": obj.priority,
            "last_seen": obj.last_seen,
            "hypothesis_source": obj.hypothesis_source,
            "stamp": obj.stamp,
            "cov6": obj.cov6,
            "colour": obj.colour,
            "track": obj.track,
        }
        fields.update(changes)
        if "cov6" in changes and changes["cov6"] is not obj.cov6:
            fields["covariance"] = sym_to_matrix(changes["cov6"])
        return ObjectInstance(**fields)

    def _replace(self, obj: ObjectInstance, **changes: Any) -> ObjectInstance:
        new = self._build(obj, **changes)
        self._put_object(new)
        return new

    def _remove(self, name: str, now: float) -> None:
        obj = self._objects[name]
        for dependant in list(self._dependants.get(name, ())):
            self._unlink(dependant, name)
            self._replace(
                self._objects[dependant], motion_model=MotionModel.STATIC, attached_to=None, stamp=now
            )
            self._record("object_updated", dependant, now)
        if obj.attached_to is not None:
            self._unlink(name, obj.attached_to)
        self._own()
        del self._objects[name]
        self._tentative.pop(name, None)
        self._moving.pop(name, None)
        self._record("object_removed", name, now)

    def _link(self, name: str, holder: str, rel: Transform) -> None:
        self._relative[name] = rel
        self._dependants.setdefault(holder, {})[name] = None

    def _unlink(self, name: str, holder: str) -> None:
        self._relative.pop(name, None)
        deps = self._dependants.get(holder)
        if deps is not None:
            deps.pop(name, None)
            if not deps:
                del self._dependants[holder]

    def _move_dependants(self, holder: str, holder_tf: Transform, now: float) -> None:
        """Move the objects attached to ``holder`` (transitively) to follow ``holder_tf``."""
        stack = [(holder, holder_tf)]
        while stack:
            current, tf = stack.pop()
            for dependant in self._dependants.get(current, ()):
                world = compose(tf, self._relative[dependant])
                self._replace(self._objects[dependant], pose=pose_from(*world))
                self._record("object_updated", dependant, now)
                if dependant in self._dependants:
                    stack.append((dependant, world))

    def _holder_transform(self, holder: str, model: MotionModel, what: str) -> Transform:
        """World transform of ``holder`` (object, hand or agent), checked against ``model``."""
        if not isinstance(holder, str):
            raise InvalidAttachment(f"{what}: holder {holder!r} must be the name of a hand, object or agent")
        owner = self._hands.get(holder)
        if owner is not None:
            return transform_of(self._agents[owner].hand_poses[holder])
        if model is MotionModel.ROBOT_HAND:
            raise InvalidAttachment(
                f"{what}: motion model 'robot_hand' needs a hand as holder, and {holder!r} is no hand "
                f"(hands: {', '.join(sorted(self._hands)) or 'none'})"
            )
        obj = self._objects.get(holder)
        if obj is not None:
            return transform_of(obj.pose)
        agent = self._agents.get(holder)
        if agent is not None:
            return transform_of(agent.pose)
        known: list[str] = [*self._hands, *self._objects, *self._agents]
        raise UnknownEntity(holder, "holder (hand, object or agent)", known)

    def _check_new_name(self, name: Any, segment: str) -> None:
        if not isinstance(name, str) or not name or name != name.strip():
            raise InvalidValue(
                f"{segment} name {name!r}: must be a non-empty string without surrounding spaces"
            )
        if name in self._objects:
            raise DuplicateInstance(name, "object instance")
        if name in self._agents:
            raise DuplicateInstance(name, "agent")
        if name in self._hands:
            raise DuplicateInstance(name, "hand")

    def _check_time(self, time: float | None, what: str) -> float:
        if time is None:
            return self._time
        if not is_number(time) or not math.isfinite(time):
            raise InvalidValue(f"{what}: time {time!r} must be a finite number [s]")
        if time < self._time:
            if self._time - time <= self._config.late_tolerance:
                return self._time
            raise TimeWentBackwards(what, time, self._time)
        return float(time)

    def _track_after_hit(self, obj: ObjectInstance) -> Track:
        """The track of ``obj`` after a detection: a lost instance is found again, and a
        tentative one counts it (confirmed at ``confirm_hits``). Called under the lock."""
        if obj.track is Track.LOST:
            logger.info("%s: seen again; no longer lost", obj.name)
            return Track.CONFIRMED
        if obj.track is not Track.TENTATIVE:
            return obj.track
        hits, looks, first = self._tentative.get(obj.name, (0, 0, obj.stamp))
        hits, looks = hits + 1, looks + 1
        if hits >= self._config.confirm_hits:
            self._tentative.pop(obj.name, None)
            return Track.CONFIRMED
        self._tentative[obj.name] = (hits, looks, first)
        return Track.TENTATIVE

    def add_object(
        self,
        name: str,
        class_name: str,
        pose: Pose,
        covariance: Any = None,
        *,
        existence: float = 1.0,
        motion_model: MotionModel | str = MotionModel.STATIC,
        attached_to: str | None = None,
        priority: float = 1.0,
        time: float | None = None,
        last_seen: float | None = None,
        hypothesis_source: str | None = None,
        colour: str | None = None,
        track: Track | str = Track.CONFIRMED,
    ) -> ObjectInstance:
        """Add an object instance.

        Args:
            name: unique entity name.
            class_name: ontology class, checked with the ``classes`` function.
            pose: world pose; for attached models, the current pose (the relative pose to
                the holder is taken from it).
            covariance: 3x3 position covariance [m^2]. If ``None``: the configured initial
                covariance, grown by the static model over ``time - last_seen`` when
                ``last_seen`` is given (a belief formed long ago is vaguer).
            existence: certainty in [0, 1].
            motion_model: a :class:`MotionModel` or its value (``"static"``, ...).
            attached_to: the holder for ``ATTACHED`` (object, hand or agent) and
                ``ROBOT_HAND`` (a hand); must be ``None`` for ``STATIC``.
            priority: localization priority, >= 0.
            time: when the instance is added [s]; ``None`` means the memory's time.
            last_seen: when it was last seen [s] (<= time), ``None`` if never.
            hypothesis_source: the strategy proposing this instance as a hypothesis.
            colour: the instance's colour; ``None``: the colour word its name starts
                with (``red_cup``), if any.
            track: ``confirmed`` (default) for what the robot was told or proposes;
                :meth:`observe` adds ``tentative`` instances itself.

        Raises:
            UnknownClass, DuplicateInstance, InvalidPose, InvalidCovariance, UnknownEntity
            (holder), InvalidAttachment, InvalidValue, TimeWentBackwards.
        """
        with self._lock:
            what = f"object {name!r}"
            self._check_new_name(name, "object instance")
            canonical = self._classes(class_name)
            position, orientation = check_pose(pose, f"pose of {what}")
            now = self._check_time(time, f"add_object({name!r})")
            model = check_motion_model(motion_model, what)
            if last_seen is not None:
                if not is_number(last_seen) or not math.isfinite(last_seen):
                    raise InvalidValue(
                        f"last_seen of {what}: {last_seen!r} must be a finite time [s] or None"
                    )
                if last_seen > now:
                    raise InvalidValue(
                        f"last_seen of {what}: {last_seen!r} is after the time of adding it ({now!r})"
                    )
            if covariance is None:
                cov6 = sym_isotropic(self._config.initial_variance)
                if last_seen is not None and model is MotionModel.STATIC:
                    cov6 = self._predict(cov6, now - float(last_seen))
            else:
                cov6 = sym_from_matrix(check_covariance(covariance, f"covariance of {what}"))
            existence_value = check_unit(existence, f"existence of {what}")
            priority_value = check_priority(priority, what)
            source = check_optional_text(hypothesis_source, f"hypothesis_source of {what}")
            colour_value = check_optional_text(colour, f"colour of {what}") or colour_of_name(name)
            track_value = check_track(track, what)
            holder_tf: Transform | None = None
            if model is MotionModel.STATIC:
                if attached_to is not None:
                    raise InvalidAttachment(
                        f"{what}: attached_to={attached_to!r} needs motion_model 'attached' or 'robot_hand', "
                        "not 'static'"
                    )
            else:
                if attached_to is None:
                    raise InvalidAttachment(
                        f"{what}: motion model {model.value!r} needs attached_to (a holder name)"
                    )
                holder_tf = self._holder_transform(attached_to, model, what)
            obj = ObjectInstance(
                name=name,
                class_name=canonical,
                pose=pose_from(position, orientation),
                covariance=sym_to_matrix(cov6),
                existence=existence_value,
                motion_model=model,
                attached_to=attached_to,
                priority=priority_value,
                last_seen=None if last_seen is None else float(last_seen),
                hypothesis_source=source,
                stamp=now,
                cov6=cov6,
                colour=colour_value,
                track=track_value,
            )
            # ---- validated: mutate
            self._time = now
            self._put_object(obj)
            if track_value is Track.TENTATIVE:
                self._tentative[name] = (1, 1, now)
            if holder_tf is not None and attached_to is not None:
                self._link(name, attached_to, relative(holder_tf, Transform(position, orientation)))
            self._record("object_added", name, now)
            changes = self._take_pending()
        self._dispatch(changes)
        return obj

    def remove_object(self, name: str) -> None:
        """Remove an object instance; objects attached to it are detached where they are."""
        with self._lock:
            self.object(name)
            self._remove(name, self._time)
            changes = self._take_pending()
        self._dispatch(changes)
