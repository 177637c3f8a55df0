"""The working memory: what the robot currently believes about objects, agents and facts.

Perception writes localizations into it (fused with a Kalman filter), skills attach and
detach grasped objects, people and action effects tell relations, and the monitor and the
domain generator read consistent snapshots of it, possibly from other threads.

Design, in short:

* Records are immutable (:mod:`knowledge.working.instances`); an update validates every
  argument first, then builds new records and swaps them in. A rejected update therefore
  leaves the memory exactly as it was.
* The three dictionaries (objects, agents, relations) are copy-on-write: a snapshot wraps
  them read-only in O(1) and the memory copies a dictionary before it next changes it.
* One re-entrant lock serialises changes and snapshots. Subscribers are called after the
  change is complete, in the thread that made it, with the lock released, so a callback
  may read or write the memory. A callback that raises is logged and recorded in
  :attr:`WorkingMemory.subscriber_errors`; the memory and the other subscribers go on.
* One name space for entities: object, agent and hand names are unique across all three,
  because a holder (``attach(cup, "left_hand")``) is looked up by name alone.
* Time is the memory's clock [s]; every update carries a time that must not be earlier
  than :attr:`WorkingMemory.time` (less ``config.late_tolerance``), which then moves
  forward to it. Subscribers in different writer threads may hear changes in a different
  order than they were made; within one thread the order is kept.

Hands. An agent's hands are agent-level attributes: each has a world pose in
:attr:`AgentInstance.hand_poses`, set with :meth:`WorkingMemory.set_hand_pose` (from the
kinematics). Moving the agent's base with :meth:`WorkingMemory.set_agent_pose` carries the
hands with it (their pose relative to the base is kept), and objects attached to a hand,
to the agent or to an attached object move along, transitively.
"""

from __future__ import annotations

import collections
import enum
import logging
import math
import threading
from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from types import MappingProxyType
from typing import Any, TypeVar

import numpy as np

from knowledge.errors import DuplicateInstance, InvalidPose, UnknownEntity
from knowledge.geometry import QUATERNION_TOLERANCE, Pose, check_covariance
from knowledge.working.association import (
    Candidate,
    Sighting,
    associate,
    colour_of_name,
    compatible,
    instance_name,
    reidentify,
)
from knowledge.working.config import WorkingMemoryConfig
from knowledge.working.errors import (
    InvalidAttachment,
    InvalidConfidence,
    InvalidValue,
    TimeWentBackwards,
)
from knowledge.working.existence import after_missed, after_seen, is_lost
from knowledge.working.fusion import (
    Fused,
    Quat,
    Sym3,
    Vec3,
    fuse_orientation,
    kalman_update,
    mahalanobis2,
    predict_static,
    sym_add,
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

__all__ = ["AGENT_KINDS", "Subscriber", "WorkingMemory"]

logger = logging.getLogger(__name__)

Subscriber = Callable[[MemoryChange], None]

#: The agent kinds the memory accepts.
AGENT_KINDS = ("robot", "human")

#: How many subscriber failures :attr:`WorkingMemory.subscriber_errors` keeps.
_MAX_SUBSCRIBER_ERRORS = 100


def _pose_from(position: Vec3, orientation: Quat) -> Pose:
    """A read-only :class:`Pose` from values the memory computed (already valid)."""
    p = np.array(position, dtype=np.float64)
    q = np.array(orientation, dtype=np.float64)
    p.setflags(write=False)
    q.setflags(write=False)
    return Pose(p, q)


def _transform_of(pose: Pose) -> Transform:
    p = pose.position.tolist()
    q = pose.orientation.tolist()
    return Transform((p[0], p[1], p[2]), (q[0], q[1], q[2], q[3]))


_E = TypeVar("_E", bound=enum.Enum)


def _enum_value(kind: type[_E], value: _E | str, what: str) -> _E:
    """``value`` as a member of ``kind``, or InvalidValue naming the valid ones."""
    if isinstance(value, kind):
        return value
    try:
        return kind(value)
    except ValueError:
        valid = ", ".join(repr(m.value) for m in kind)
        raise InvalidValue(f"{what}: {value!r} is not one of {valid}") from None


def _is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


class WorkingMemory:
    """Object and agent instances and relations, fused, predicted and observable.

    Args:
        classes: checks an object class name and returns it, raising
            :class:`~knowledge.errors.UnknownClass` for an unknown one (the real one is
            ``Ontology.check_class``).
        config: rates and thresholds; :class:`WorkingMemoryConfig` defaults if ``None``.
        is_a: ``is_a(sub, ancestor)`` of the ontology, for association's class
            compatibility (``Ontology.is_a``); ``None``: classes match only when equal.
    """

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

    # ------------------------------------------------------------------ reading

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

    # ------------------------------------------------------------ subscribers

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

    # ---------------------------------------------------------------- objects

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
            position, orientation = self._check_pose(pose, f"pose of {what}")
            now = self._check_time(time, f"add_object({name!r})")
            model = self._check_motion_model(motion_model, what)
            if last_seen is not None:
                if not _is_number(last_seen) or not math.isfinite(last_seen):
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
            existence_value = self._check_unit(existence, f"existence of {what}")
            priority_value = self._check_priority(priority, what)
            source = self._check_optional_text(hypothesis_source, f"hypothesis_source of {what}")
            colour_value = self._check_optional_text(colour, f"colour of {what}") or colour_of_name(name)
            track_value = self._check_track(track, what)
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
                pose=_pose_from(position, orientation),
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

    def localize(
        self, name: str, pose: Pose, confidence: float, time: float, *, variance: float | None = None
    ) -> ObjectInstance:
        """Fuse a localization of object ``name`` and return the updated instance.

        The position goes through a Kalman update with measurement noise
        ``variance * I`` (default ``(measurement_std / confidence)^2``; :meth:`observe`
        passes the recognizer's own) after the motion model's prediction up to
        ``time``; the orientation moves towards the measured one by the mean Kalman gain
        (:func:`~knowledge.working.fusion.fuse_orientation`). The existence certainty
        rises, ``last_seen`` becomes ``time``, and a hypothesis counts as seen
        (``hypothesis_source`` becomes ``None``). A confident localization of a static,
        unheld object far outside its belief (see ``WorkingMemoryConfig.jump_distance``)
        restarts the belief at the measurement, with a standard deviation of half the jump
        (it may still be moving). An attached object keeps its holder and
        takes the corrected pose as its new relative pose; objects attached to this one
        move with it. A tentative instance counts a detection towards its confirmation;
        a lost one is found again (confirmed).

        Raises:
            UnknownEntity, InvalidPose, InvalidConfidence, InvalidValue (variance),
            TimeWentBackwards.
        """
        with self._lock:
            obj = self._objects.get(name)
            if obj is None:
                raise UnknownEntity(name, "object instance", self._objects.keys())
            if not (_is_number(confidence) and 0.0 < confidence <= 1.0):
                raise InvalidConfidence(f"localize({name!r})", confidence)
            z, q_meas = self._check_pose(pose, f"localization of object {name!r}")
            now = self._check_time(time, f"localize({name!r})")
            if variance is not None and not (
                _is_number(variance) and math.isfinite(variance) and variance > 0.0
            ):
                raise InvalidValue(
                    f"localize({name!r}): variance {variance!r} must be a finite number > 0 [m^2]"
                )
            cfg = self._config
            cov6 = obj.cov6
            if obj.motion_model is MotionModel.STATIC:
                cov6 = predict_static(
                    cov6, now - obj.stamp, cfg.static_process_noise, cfg.max_position_variance
                )
            prior = obj.pose
            pp = prior.position.tolist()
            pq = prior.orientation.tolist()
            r = cfg.measurement_variance(confidence) if variance is None else float(variance)
            mean = (pp[0], pp[1], pp[2])
            if self._moved(obj, mean, cov6, z, r, confidence):
                # moved: start over where it was seen. Something that just moved that far
                # may still be moving (falling, carried): until the next look says otherwise
                # it is as uncertain as half the jump, so association still finds it there.
                jump = math.dist(mean, z)
                fused = Fused(z, sym_isotropic(max(r, (jump / 2.0) ** 2)), 1.0)
                self._moving[name] = now
                q_new = q_meas
                logger.info("%s: seen %.2f m from its belief; the belief restarts there", name, jump)
            else:
                fused = kalman_update(mean, cov6, z, r)
                q_new = fuse_orientation((pq[0], pq[1], pq[2], pq[3]), q_meas, fused.gain)
                step = math.dist(mean, fused.mean)
                if step > cfg.jump_distance and obj.motion_model is MotionModel.STATIC:
                    # a vague belief (a released or dropped object) pulled this far by one
                    # sighting: the same rule as a restart, it may still be moving (falling)
                    floor = (step / 2.0) ** 2
                    self._moving[name] = now
                    c = fused.covariance
                    if min(c[0], c[3], c[5]) < floor:
                        fused = Fused(
                            fused.mean,
                            (c[0] + floor, c[1], c[2], c[3] + floor, c[4], c[5] + floor),
                            fused.gain,
                        )
            new = ObjectInstance(
                name,
                obj.class_name,
                _pose_from(fused.mean, q_new),
                sym_to_matrix(fused.covariance),
                after_seen(obj.existence, confidence, cfg.existence_gain),
                obj.motion_model,
                obj.attached_to,
                obj.priority,
                now,
                None,
                now,
                fused.covariance,
                obj.colour,
                self._track_after_hit(obj),
            )
            self._time = now
            self._put_object(new)
            if obj.attached_to is not None:
                holder_tf = self._holder_transform(obj.attached_to, obj.motion_model, f"object {name!r}")
                self._relative[name] = relative(holder_tf, Transform(fused.mean, q_new))
            self._record("object_updated", name, now)
            if name in self._dependants:
                self._move_dependants(name, Transform(fused.mean, q_new), now)
            changes = self._take_pending()
        if changes:
            self._dispatch(changes)
        return new

    def not_seen(self, name: str, time: float) -> ObjectInstance | None:
        """Record that object ``name`` should have been visible at ``time`` but was not.

        The existence certainty decays by ``existence_decay``; below ``lost_threshold``
        the object is marked lost (:class:`Track`): kept where memory last had it, for a
        search, but no longer planned with. A tentative instance counts the look against
        its confirmation and is removed (``None`` returned) once it can no longer be
        confirmed: a ghost's spot, looked at again, shows nothing.
        """
        with self._lock:
            obj = self.object(name)
            now = self._check_time(time, f"not_seen({name!r})")
            cfg = self._config
            existence = after_missed(obj.existence, cfg.existence_decay)
            self._time = now
            track: Track | None = obj.track
            if track is Track.TENTATIVE:
                hits, looks, first = self._tentative.get(name, (1, 1, now))
                looks += 1
                self._tentative[name] = (hits, looks, first)
                if hits + (cfg.confirm_looks - looks) < cfg.confirm_hits:
                    track = None  # it cannot reach confirm_hits within confirm_looks any more
            elif is_lost(existence, cfg.lost_threshold):
                if track is not Track.LOST:
                    logger.info("%s: not seen where believed; marked lost", name)
                track = Track.LOST
            if track is None:
                self._remove(name, now)
                result = None
            else:
                cov6 = obj.cov6
                if obj.motion_model is MotionModel.STATIC:
                    cov6 = self._predict(cov6, now - obj.stamp)
                result = self._replace(obj, existence=existence, cov6=cov6, stamp=now, track=track)
                self._record("object_updated", name, now)
            changes = self._take_pending()
        self._dispatch(changes)
        return result

    def lose(self, name: str, time: float) -> ObjectInstance | None:
        """The robot looked for object ``name`` where memory believes it and did not find it:
        marked lost at once (kept where memory had it, for a search, out of plans); a
        tentative instance is dropped (None returned).

        Why not :meth:`not_seen`'s slow decay: a deliberate look at the believed spot is
        stronger evidence than a glance, and the spot may show another object (a plate where
        the bowl was believed), which the glances do not count against the bowl; the grasp
        then looked for the bowl there five times and gave up.
        """
        with self._lock:
            obj = self.object(name)
            now = self._check_time(time, f"lose({name!r})")
            self._time = now
            if obj.track is Track.TENTATIVE:
                self._remove(name, now)
                result = None
            else:
                if obj.track is not Track.LOST:
                    logger.info("%s: looked for where believed, not there; marked lost", name)
                result = self._replace(obj, track=Track.LOST, stamp=max(obj.stamp, now))
                self._record("object_updated", name, now)
            changes = self._take_pending()
        self._dispatch(changes)
        return result

    def observe(
        self, sightings: Sequence[Sighting], time: float, *, in_view: Collection[str] = ()
    ) -> tuple[str | None, ...]:
        """Take one look's sightings: associate, fuse, and add what no instance took.

        Each sighting is associated (:mod:`knowledge.working.association`) with at most one
        compatible instance and fused into it with :meth:`localize` at the sighting's own
        variance; one that no instance takes becomes a new *tentative* instance named after
        its class and colour (``cup_1``), which plans ignore until it is confirmed. A
        sighting carries no identity, so nothing here can copy a name from the world.
        Tentative instances older than ``tentative_timeout`` are dropped first. ``in_view``
        names the instances whose believed position is in the camera's image: those the
        gate did not reach may be re-identified with what is left
        (:func:`~knowledge.working.association.reidentify`).

        A doubtful sighting (confidence below ``doubtful_confidence``) that no instance took
        starts no instance: where it overlaps an established instance of another class not
        seen in this look (a confusion) it counts as a sighting of that one, else it is
        left out. A tentative instance that comes to stand where an established one of a
        compatible class stands is merged into it.

        Returns, per sighting, the name of the instance it was fused into, made, or taken
        for; None for a doubtful sighting left out.

        Raises:
            InvalidValue (not a :class:`Sighting`), UnknownClass (a new sighting's class),
            TimeWentBackwards.
        """
        cfg = self._config
        with self._lock:
            now = self._check_time(time, "observe")
            for s in sightings:
                if not isinstance(s, Sighting):
                    raise InvalidValue(
                        f"observe: {s!r} is no knowledge.working.association.Sighting "
                        "(class, colour, pose, covariance, confidence)"
                    )
            stale = [
                n for n, (_h, _l, first) in self._tentative.items() if now - first > cfg.tentative_timeout
            ]
            for old in stale:
                if old in self._objects:
                    self._remove(old, now)
                else:
                    del self._tentative[old]
            candidates = []
            base, cap = cfg.association_move_std**2, cfg.association_move_max_std**2
            for o in self._objects.values():
                p = o.pose.position.tolist()
                cov6 = o.cov6
                if o.motion_model is MotionModel.STATIC:
                    cov6 = self._predict(cov6, now - o.stamp)
                unseen = now - (o.last_seen if o.last_seen is not None else o.stamp)
                allowance = min(base + cfg.association_move_rate * max(unseen, 0.0), max(cap, base))
                if o.attached_to is not None:
                    # a held object moves with the arm, whose pose memory follows only by the
                    # base and now and then a localization: it may be anywhere within reach of
                    # where memory last had it relative to the holder
                    allowance = max(allowance, cfg.association_move_max_std**2)
                candidates.append(
                    Candidate(
                        o.name,
                        o.class_name,
                        o.colour,
                        (p[0], p[1], p[2]),
                        cov6,
                        allowance,
                        held=o.attached_to is not None,
                    )
                )
            match = associate(
                sightings,
                candidates,
                gate=cfg.association_gate,
                is_a=self._is_a,
                doubtful=cfg.doubtful_confidence,
                doubtful_allowance=base,
                doubtful_distance=cfg.doubtful_distance,
            )
            if in_view and None in match:
                # what was seen a moment ago has not gone far unseen, unless it was seen moving
                # (a dropped cup falls 20 cm between two looks, past any gate)
                looked_away = {
                    n
                    for n in in_view
                    if n in self._objects
                    and (
                        now - (self._objects[n].last_seen or -math.inf) >= cfg.reidentify_after
                        or now - self._moving.get(n, -math.inf) <= cfg.reidentify_after
                    )
                }
                match = reidentify(
                    sightings,
                    candidates,
                    match,
                    looked_away,
                    max_distance=cfg.reidentify_distance,
                    is_a=self._is_a,
                    min_confidence=cfg.reidentify_confidence,
                )
            explained = self._explain_doubtful(sightings, candidates, match)
            self._time = now
            changes = self._take_pending()
        self._dispatch(changes)
        names: list[str | None] = []
        for i, (s, j) in enumerate(zip(sightings, match, strict=True)):
            name: str | None
            if i in explained:
                name = explained[i]
            elif j is not None and candidates[j].name in self._objects:
                name = candidates[j].name
                self.localize(name, s.pose, s.confidence, now, variance=s.variance)
            elif s.confidence < cfg.doubtful_confidence:
                # a doubtful sighting confirms what memory has, and starts nothing: a ghost,
                # a confusion, a glimpse of an object half hidden (the bowl behind the stirring
                # whisk became a second bowl, confirmed by the next looks, and the salad bowl
                # was lost); what is really there is seen clearly soon enough
                name = None
            else:
                with self._lock:
                    name = instance_name(s.class_name, s.colour, self._name_taken)
                    logger.info("%s: new tentative instance at %s", name, s.pose.position.round(3).tolist())
                    if logger.isEnabledFor(logging.DEBUG):
                        near = sorted(
                            (math.dist(c.position, s.pose.position.tolist()), c.name, c.allowance)
                            for c in candidates
                            if compatible(s.class_name, s.colour, c.class_name, c.colour, self._is_a)
                        )[:2]
                        logger.debug(
                            "  nearest compatible (distance, name, allowance): %s; look had %d",
                            near,
                            len(sightings),
                        )
                    self.add_object(
                        name,
                        s.class_name,
                        s.pose,
                        s.covariance,
                        existence=cfg.new_existence,
                        time=now,
                        last_seen=now,
                        colour=s.colour,
                        track=Track.TENTATIVE,
                    )
            names.append(name)
        self._merge_tentative(now)
        return tuple(names)

    def _explain_doubtful(
        self, sightings: Sequence[Sighting], candidates: Sequence[Candidate], match: Sequence[int | None]
    ) -> dict[int, str]:
        """Doubtful sightings that no instance took but that lie where an established
        instance of another class stands, unseen in this look: sighting index -> instance.

        A recognizer that confuses a class (the bowl seen as a plate) reports the object
        where it is, at half its confidence, and not also as itself. Such a sighting starts
        no instance (a tentative plate at the bowl's spot was seen as often as the
        confusion recurs, and one in a long run was confirmed); it is counted as a sighting
        of the instance it overlaps, without fusing its class or pose.
        """
        cfg = self._config
        taken = {j for j in match if j is not None}
        out: dict[int, str] = {}
        for i, (s, j) in enumerate(zip(sightings, match, strict=True)):
            if j is not None or s.confidence >= cfg.doubtful_confidence:
                continue
            z = s.pose.position.tolist()
            r = sym_from_matrix(s.covariance)
            at = (float(z[0]), float(z[1]), float(z[2]))
            best: tuple[float, str, int] | None = None
            for k, c in enumerate(candidates):
                if k in taken or c.name in self._tentative or c.held:
                    continue
                if math.dist(c.position, at) > cfg.confusion_radius:
                    continue
                d2 = mahalanobis2(c.position, sym_add(c.covariance, r), at, 0.0)
                if d2 <= cfg.association_gate and (best is None or (d2, c.name) < best[:2]):
                    best = (d2, c.name, k)
            if best is not None:
                out[i] = best[1]
                taken.add(best[2])
                logger.debug("a doubtful %s sighting taken for %s, which stands there", s.class_name, best[1])
        return out

    def _merge_tentative(self, now: float) -> None:
        """Drop tentative instances that now coincide with an established one of a compatible
        class (within the association gate of both covariances, no move allowance).

        Why: a tentative instance is made when a sighting fell outside its object's gate
        (the whisk seen where it was set down, its belief still at the hand); once the
        belief catches up, both stand on one spot, and a second whisk would be confirmed
        and planned with. What it has seen, the established instance has seen since.
        """
        if not self._tentative:
            return
        cfg = self._config
        drop: list[str] = []
        with self._lock:
            for name in list(self._tentative):
                t = self._objects.get(name)
                if t is None or t.track is not Track.TENTATIVE:
                    continue
                tp = t.pose.position.tolist()
                for o in self._objects.values():
                    if o.name == name or o.name in self._tentative or o.track is Track.TENTATIVE:
                        continue
                    if not compatible(t.class_name, t.colour, o.class_name, o.colour, self._is_a):
                        continue
                    op = o.pose.position.tolist()
                    d2 = mahalanobis2(
                        (op[0], op[1], op[2]), sym_add(t.cov6, o.cov6), (tp[0], tp[1], tp[2]), 0.0
                    )
                    if d2 <= cfg.association_gate:
                        drop.append(name)
                        logger.info("%s: tentative, stands where %s is; merged into it", name, o.name)
                        break
            for name in drop:
                self._remove(name, now)
            changes = self._take_pending()
        self._dispatch(changes)

    def _name_taken(self, name: str) -> bool:
        return name in self._objects or name in self._agents or name in self._hands

    def advance(self, time: float) -> None:
        """Move the clock to ``time`` and apply the motion models to every object.

        Static objects' covariances grow by ``static_process_noise * dt`` per axis (capped
        at ``max_position_variance``); attached objects already follow their holders.
        """
        with self._lock:
            now = self._check_time(time, "advance")
            updates: list[ObjectInstance] = []
            for obj in self._objects.values():
                if obj.motion_model is MotionModel.STATIC and obj.stamp < now:
                    cov6 = self._predict(obj.cov6, now - obj.stamp)
                    if cov6 is not obj.cov6:
                        updates.append(self._build(obj, cov6=cov6, stamp=now))
            self._time = now
            for new in updates:
                self._put_object(new)
                self._record("object_updated", new.name, now)
            changes = self._take_pending()
        self._dispatch(changes)

    def attach(
        self,
        name: str,
        holder: str,
        time: float,
        *,
        motion_model: MotionModel | str = MotionModel.ATTACHED,
        taken_at: Pose | None = None,
    ) -> None:
        """Attach object ``name`` to ``holder`` (a hand, an object or an agent) at ``time``.

        The object's current pose relative to the holder is kept from now on. With
        ``taken_at``, the holder's pose when it took the object (a hand's when its fingers
        closed), the object's pose relative to *that* pose is kept instead, and the object
        is moved to where the holder has carried it since: a grasp is verified after the
        lift and the carry, and memory's belief of the object is still where it stood. A
        static object's covariance is first predicted up to ``time``; while attached it stays.

        Raises:
            UnknownEntity (object or holder), InvalidAttachment (itself, a cycle, or
            ``robot_hand`` on a holder that is not a hand), TimeWentBackwards.
        """
        with self._lock:
            obj = self.object(name)
            what = f"attach({name!r}, {holder!r})"
            model = self._check_motion_model(motion_model, what)
            if model is MotionModel.STATIC:
                raise InvalidAttachment(
                    f"{what}: motion_model must be 'attached' or 'robot_hand', not 'static'"
                )
            now = self._check_time(time, what)
            if holder == name:
                raise InvalidAttachment(f"{what}: an object cannot be attached to itself")
            holder_tf = self._holder_transform(holder, model, f"object {name!r}")
            cursor: str | None = holder
            while cursor is not None:
                holder_obj = self._objects.get(cursor)
                cursor = None if holder_obj is None else holder_obj.attached_to
                if cursor == name:
                    raise InvalidAttachment(f"{what}: {holder!r} is itself (indirectly) attached to {name!r}")
            cov6 = obj.cov6
            if obj.motion_model is MotionModel.STATIC:
                cov6 = self._predict(cov6, now - obj.stamp)
            self._time = now
            if obj.attached_to is not None:
                self._unlink(name, obj.attached_to)
            taken_tf = holder_tf
            if taken_at is not None:
                taken_tf = Transform(*self._check_pose(taken_at, f"{what}: taken_at"))
            rel = relative(taken_tf, _transform_of(obj.pose))
            pose = obj.pose if taken_at is None else _pose_from(*compose(holder_tf, rel))
            self._replace(obj, pose=pose, motion_model=model, attached_to=holder, cov6=cov6, stamp=now)
            self._link(name, holder, rel)
            self._record("object_updated", name, now)
            changes = self._take_pending()
        self._dispatch(changes)

    def detach(self, name: str, pose: Pose | None = None, time: float | None = None) -> None:
        """Release object ``name`` from its holder; it becomes static at ``pose``.

        ``pose`` ``None`` keeps the current pose; ``time`` ``None`` means the memory's
        time. Objects attached to this one follow it to ``pose``.

        Raises:
            UnknownEntity, InvalidAttachment (not attached), InvalidPose, TimeWentBackwards.
        """
        with self._lock:
            obj = self.object(name)
            if obj.attached_to is None:
                raise InvalidAttachment(
                    f"detach({name!r}): object is not attached to anything (motion model static)"
                )
            checked = None if pose is None else self._check_pose(pose, f"pose of object {name!r}")
            now = self._check_time(time, f"detach({name!r})")
            self._time = now
            self._unlink(name, obj.attached_to)
            new_pose = obj.pose if checked is None else _pose_from(*checked)
            self._replace(obj, pose=new_pose, motion_model=MotionModel.STATIC, attached_to=None, stamp=now)
            self._record("object_updated", name, now)
            if checked is not None and name in self._dependants:
                self._move_dependants(name, Transform(*checked), now)
            changes = self._take_pending()
        self._dispatch(changes)

    def let_go(self, name: str, position: Sequence[float], variance: float, time: float) -> ObjectInstance:
        """Believe that object ``name`` fell from its holder or was taken: it is released and
        believed at ``position`` with ``variance`` [m^2] on each axis, a guess that the next
        sighting replaces rather than is averaged with. Its class, orientation, existence,
        priority, last sighting and colour are kept.

        Raises:
            UnknownEntity, InvalidPose, TimeWentBackwards.
        """
        obj = self.object(name)
        self.remove_object(name)
        return self.add_object(
            name,
            obj.class_name,
            Pose.make(position, tuple(float(v) for v in obj.pose.orientation)),
            np.eye(3) * variance,
            existence=obj.existence,
            priority=obj.priority,
            time=time,
            last_seen=obj.last_seen,
            colour=obj.colour,
        )

    def set_priority(self, name: str, priority: float, time: float | None = None) -> ObjectInstance:
        """Change an object's localization priority (>= 0)."""
        with self._lock:
            obj = self.object(name)
            value = self._check_priority(priority, f"object {name!r}")
            now = self._check_time(time, f"set_priority({name!r})")
            self._time = now
            new = self._replace(obj, priority=value)
            self._record("object_updated", name, now)
            changes = self._take_pending()
        self._dispatch(changes)
        return new

    # ----------------------------------------------------------------- agents

    def add_agent(
        self,
        name: str,
        kind: str,
        pose: Pose,
        hands: Sequence[str] = (),
        joint_state: Mapping[str, float] | None = None,
        time: float | None = None,
        *,
        hand_poses: Mapping[str, Pose] | None = None,
    ) -> AgentInstance:
        """Add the robot or a human.

        Args:
            name: unique entity name.
            kind: ``"robot"`` or ``"human"``.
            pose: base pose, world frame.
            hands: hand names, unique among all entities (e.g. ``"left_hand"``).
            joint_state: joint name -> position.
            time: ``None`` means the memory's time.
            hand_poses: world pose per hand; a hand without one starts at the base pose.

        Notified as ``agent_updated``.
        """
        with self._lock:
            self._check_new_name(name, "agent")
            what = f"agent {name!r}"
            if kind not in AGENT_KINDS:
                raise InvalidValue(
                    f"kind of {what}: {kind!r} is not one of {', '.join(map(repr, AGENT_KINDS))}"
                )
            base_checked = self._check_pose(pose, f"pose of {what}")
            if isinstance(hands, str):
                raise InvalidValue(
                    f"hands of {what}: pass a sequence of hand names, not the string {hands!r}"
                )
            hand_names = tuple(hands)
            for hand in hand_names:
                if hand == name:
                    raise DuplicateInstance(hand, "hand")
                self._check_new_name(hand, "hand")
            if len(set(hand_names)) != len(hand_names):
                dup = next(h for h in hand_names if hand_names.count(h) > 1)
                raise DuplicateInstance(dup, "hand")
            poses: dict[str, Pose] = {}
            for hand, hand_pose in (hand_poses or {}).items():
                if hand not in hand_names:
                    raise UnknownEntity(hand, f"hand of {what}", hand_names)
                poses[hand] = _pose_from(*self._check_pose(hand_pose, f"pose of hand {hand!r}"))
            state = self._check_joint_state(joint_state or {}, what)
            now = self._check_time(time, f"add_agent({name!r})")
            base = _pose_from(*base_checked)
            agent = AgentInstance(
                name=name,
                kind=kind,
                pose=base,
                hands=hand_names,
                joint_state=MappingProxyType(state),
                hand_poses=MappingProxyType({h: poses.get(h, base) for h in hand_names}),
            )
            self._time = now
            self._put_agent(agent)
            for hand in hand_names:
                self._hands[hand] = name
            self._record("agent_updated", name, now)
            changes = self._take_pending()
        self._dispatch(changes)
        return agent

    def set_agent_pose(self, name: str, pose: Pose, time: float) -> None:
        """Move agent ``name``'s base; its hands and everything attached move along."""
        with self._lock:
            agent = self.agent(name)
            checked = self._check_pose(pose, f"pose of agent {name!r}")
            now = self._check_time(time, f"set_agent_pose({name!r})")
            old_base = _transform_of(agent.pose)
            new_base = Transform(*checked)
            hand_tfs: dict[str, Transform] = {}
            for hand, hand_pose in agent.hand_poses.items():
                hand_tfs[hand] = compose(new_base, relative(old_base, _transform_of(hand_pose)))
            new_agent = AgentInstance(
                name=name,
                kind=agent.kind,
                pose=_pose_from(*checked),
                hands=agent.hands,
                joint_state=agent.joint_state,
                hand_poses=MappingProxyType({h: _pose_from(*tf) for h, tf in hand_tfs.items()}),
            )
            self._time = now
            self._put_agent(new_agent)
            self._record("agent_updated", name, now)
            self._move_dependants(name, new_base, now)
            for hand, tf in hand_tfs.items():
                self._move_dependants(hand, tf, now)
            changes = self._take_pending()
        self._dispatch(changes)

    def set_hand_pose(self, agent: str, hand: str, pose: Pose, time: float) -> None:
        """Set the world pose of ``agent``'s hand ``hand``; objects attached to it follow."""
        with self._lock:
            current = self.agent(agent)
            if hand not in current.hand_poses:
                raise UnknownEntity(hand, f"hand of agent {agent!r}", current.hands)
            checked = self._check_pose(pose, f"pose of hand {hand!r}")
            now = self._check_time(time, f"set_hand_pose({agent!r}, {hand!r})")
            hand_poses = dict(current.hand_poses)
            hand_poses[hand] = _pose_from(*checked)
            self._time = now
            self._put_agent(
                AgentInstance(
                    name=current.name,
                    kind=current.kind,
                    pose=current.pose,
                    hands=current.hands,
                    joint_state=current.joint_state,
                    hand_poses=MappingProxyType(hand_poses),
                )
            )
            self._record("agent_updated", agent, now)
            self._move_dependants(hand, Transform(*checked), now)
            changes = self._take_pending()
        self._dispatch(changes)

    def set_joint_state(self, name: str, joint_state: Mapping[str, float], time: float) -> None:
        """Merge ``joint_state`` (joint -> position) into agent ``name``'s joint state."""
        with self._lock:
            current = self.agent(name)
            update = self._check_joint_state(joint_state, f"agent {name!r}")
            now = self._check_time(time, f"set_joint_state({name!r})")
            state = dict(current.joint_state)
            state.update(update)
            self._time = now
            self._put_agent(
                AgentInstance(
                    name=current.name,
                    kind=current.kind,
                    pose=current.pose,
                    hands=current.hands,
                    joint_state=MappingProxyType(state),
                    hand_poses=current.hand_poses,
                )
            )
            self._record("agent_updated", name, now)
            changes = self._take_pending()
        self._dispatch(changes)

    # -------------------------------------------------------------- relations

    def tell(
        self,
        predicate: str,
        args: Sequence[str],
        value: bool = True,
        *,
        source: str,
        time: float | None = None,
        estimate: float | None = None,
        confidence: float | None = None,
    ) -> Relation:
        """Record the ground fact ``predicate(args) = value``, told by ``source`` at ``time``.

        A fact a skill measured may carry its ``estimate`` (the quantity it was decided
        from, a finite number >= 0) and ``confidence`` (in (0, 1]).

        Telling a fact again replaces its value, source and time (it keeps its place in
        :meth:`relations`). The arguments are not checked against the instances: facts
        may be about locations or doors that are not object instances.

        Raises:
            InvalidValue (empty predicate, args a string or with empty names, value not a
            bool, empty source, estimate not a finite number >= 0), InvalidConfidence,
            TimeWentBackwards.
        """
        with self._lock:
            key = self._check_relation_key(predicate, args)
            if estimate is not None and not (
                _is_number(estimate) and math.isfinite(estimate) and estimate >= 0
            ):
                raise InvalidValue(f"tell {_fmt(key)}: estimate {estimate!r} must be a finite number >= 0")
            if confidence is not None and not (_is_number(confidence) and 0.0 < confidence <= 1.0):
                raise InvalidConfidence(f"tell {_fmt(key)}", confidence)
            if not isinstance(value, bool):
                raise InvalidValue(f"tell {_fmt(key)}: value {value!r} must be True or False")
            src = self._check_optional_text(source, f"source of {_fmt(key)}")
            if src is None:
                raise InvalidValue(
                    f"tell {_fmt(key)}: source must name who told it (a person or an action effect)"
                )
            now = self._check_time(time, f"tell {_fmt(key)}")
            rel = Relation(
                predicate=key[0],
                args=key[1],
                value=value,
                source=src,
                time=now,
                estimate=None if estimate is None else float(estimate),
                confidence=None if confidence is None else float(confidence),
            )
            self._time = now
            self._own()
            self._relations[key] = rel
            self._relations_tuple = None
            self._record("relation_told", key[0], now, key[1])
            changes = self._take_pending()
        self._dispatch(changes)
        return rel

    def retract(self, predicate: str, args: Sequence[str]) -> None:
        """Forget the told fact ``predicate(args)``; :class:`UnknownEntity` if none was told."""
        with self._lock:
            key = self._check_relation_key(predicate, args)
            if key not in self._relations:
                raise UnknownEntity(_fmt(key), "relation", (_fmt(k) for k in self._relations))
            self._own()
            del self._relations[key]
            self._relations_tuple = None
            self._record("relation_retracted", key[0], self._time, key[1])
            changes = self._take_pending()
        self._dispatch(changes)

    # -------------------------------------------------------------- internals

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
                self._replace(self._objects[dependant], pose=_pose_from(*world))
                self._record("object_updated", dependant, now)
                if dependant in self._dependants:
                    stack.append((dependant, world))

    def _holder_transform(self, holder: str, model: MotionModel, what: str) -> Transform:
        """World transform of ``holder`` (object, hand or agent), checked against ``model``."""
        if not isinstance(holder, str):
            raise InvalidAttachment(f"{what}: holder {holder!r} must be the name of a hand, object or agent")
        owner = self._hands.get(holder)
        if owner is not None:
            return _transform_of(self._agents[owner].hand_poses[holder])
        if model is MotionModel.ROBOT_HAND:
            raise InvalidAttachment(
                f"{what}: motion model 'robot_hand' needs a hand as holder, and {holder!r} is no hand "
                f"(hands: {', '.join(sorted(self._hands)) or 'none'})"
            )
        obj = self._objects.get(holder)
        if obj is not None:
            return _transform_of(obj.pose)
        agent = self._agents.get(holder)
        if agent is not None:
            return _transform_of(agent.pose)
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
        if not _is_number(time) or not math.isfinite(time):
            raise InvalidValue(f"{what}: time {time!r} must be a finite number [s]")
        if time < self._time:
            if self._time - time <= self._config.late_tolerance:
                return self._time
            raise TimeWentBackwards(what, time, self._time)
        return float(time)

    @staticmethod
    def _check_pose(pose: Any, what: str) -> tuple[Vec3, Quat]:
        """Plain-float position and orientation of a valid pose, else :class:`InvalidPose`."""
        if not isinstance(pose, Pose):
            raise InvalidPose(
                f"{what}: expected a knowledge.geometry.Pose (use Pose.make), got {type(pose).__name__}"
            )
        try:
            p0, p1, p2 = pose.position.tolist()
            w, x, y, z = pose.orientation.tolist()
        except (AttributeError, ValueError, TypeError):
            raise InvalidPose(f"{what}: position needs 3 numbers and orientation 4 (w, x, y, z)") from None
        if not math.isfinite(p0 + p1 + p2):
            raise InvalidPose(f"{what}: position {[p0, p1, p2]} contains NaN or infinity")
        norm = math.sqrt(w * w + x * x + y * y + z * z)
        if not math.isfinite(norm):
            raise InvalidPose(f"{what}: quaternion {[w, x, y, z]} contains NaN or infinity")
        if abs(norm - 1.0) > QUATERNION_TOLERANCE:
            raise InvalidPose(
                f"{what}: quaternion {[w, x, y, z]} has norm {norm:.4f}; it must be a unit quaternion"
            )
        if norm != 1.0:
            w, x, y, z = w / norm, x / norm, y / norm, z / norm
        return (p0, p1, p2), (w, x, y, z)

    @staticmethod
    def _check_track(value: Track | str, what: str) -> Track:
        return _enum_value(Track, value, f"track of {what}")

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

    @staticmethod
    def _check_motion_model(value: MotionModel | str, what: str) -> MotionModel:
        return _enum_value(MotionModel, value, f"motion model of {what}")

    @staticmethod
    def _check_unit(value: float, what: str) -> float:
        if not (_is_number(value) and 0.0 <= value <= 1.0):
            raise InvalidValue(f"{what}: {value!r} must be a number in [0, 1]")
        return float(value)

    @staticmethod
    def _check_priority(value: float, what: str) -> float:
        if not (_is_number(value) and math.isfinite(value) and value >= 0.0):
            raise InvalidValue(f"priority of {what}: {value!r} must be a finite number >= 0")
        return float(value)

    @staticmethod
    def _check_optional_text(value: str | None, what: str) -> str | None:
        if value is None:
            return None
        if not isinstance(value, str) or not value.strip():
            raise InvalidValue(f"{what}: {value!r} must be a non-empty string or None")
        return value

    @staticmethod
    def _check_joint_state(state: Mapping[str, float], what: str) -> dict[str, float]:
        if not isinstance(state, Mapping):
            raise InvalidValue(
                f"joint state of {what}: expected a mapping joint name -> position, got {state!r}"
            )
        result: dict[str, float] = {}
        for joint, position in state.items():
            if not isinstance(joint, str) or not joint:
                raise InvalidValue(f"joint state of {what}: joint name {joint!r} must be a non-empty string")
            if not (_is_number(position) and math.isfinite(position)):
                raise InvalidValue(
                    f"joint state of {what}: position of {joint!r} is {position!r}; need a finite number"
                )
            result[joint] = float(position)
        return result

    @staticmethod
    def _check_relation_key(predicate: str, args: Iterable[str]) -> RelationKey:
        if not isinstance(predicate, str) or not predicate or any(ch in predicate for ch in " ()\t\n"):
            raise InvalidValue(
                f"relation predicate {predicate!r}: must be a non-empty name without spaces or parentheses"
            )
        if isinstance(args, str):
            raise InvalidValue(
                f"relation {predicate!r}: args must be a sequence of names, not the string {args!r} "
                f"(write ({args!r},) for one argument)"
            )
        arg_tuple = tuple(args)
        for arg in arg_tuple:
            if not isinstance(arg, str) or not arg:
                raise InvalidValue(f"relation {predicate!r}: argument {arg!r} must be a non-empty name")
        return predicate, arg_tuple


def _fmt(key: RelationKey) -> str:
    return f"{key[0]}({', '.join(key[1])})"
