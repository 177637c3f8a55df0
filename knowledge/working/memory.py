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

import logging
import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType

import numpy as np

from knowledge.errors import DuplicateInstance, UnknownEntity
from knowledge.geometry import Pose
from knowledge.working.checks import (
    check_joint_state,
    check_motion_model,
    check_optional_text,
    check_pose,
    check_priority,
    check_relation_key,
    is_number,
)
from knowledge.working.core import (
    AGENT_KINDS,
    Subscriber,
    pose_from,
    relation_text,
    transform_of,
)
from knowledge.working.errors import InvalidAttachment, InvalidConfidence, InvalidValue
from knowledge.working.instances import (
    AgentInstance,
    MotionModel,
    ObjectInstance,
    Relation,
)
from knowledge.working.perceiving import Perceiving
from knowledge.working.transforms import Transform, compose, relative

__all__ = ["AGENT_KINDS", "Subscriber", "WorkingMemory"]

logger = logging.getLogger(__name__)


class WorkingMemory(Perceiving):
    """Object and agent instances and relations, fused, predicted and observable.

    Args:
        classes: checks an object class name and returns it, raising
            :class:`~knowledge.errors.UnknownClass` for an unknown one (the real one is
            ``Ontology.check_class``).
        config: rates and thresholds; :class:`WorkingMemoryConfig` defaults if ``None``.
        is_a: ``is_a(sub, ancestor)`` of the ontology, for association's class
            compatibility (``Ontology.is_a``); ``None``: classes match only when equal.
    """

    # ------------------------------------------------------------------ reading

    # ------------------------------------------------------------ subscribers

    # ---------------------------------------------------------------- objects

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
            model = check_motion_model(motion_model, what)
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
                taken_tf = Transform(*check_pose(taken_at, f"{what}: taken_at"))
            rel = relative(taken_tf, transform_of(obj.pose))
            pose = obj.pose if taken_at is None else pose_from(*compose(holder_tf, rel))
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
            checked = None if pose is None else check_pose(pose, f"pose of object {name!r}")
            now = self._check_time(time, f"detach({name!r})")
            self._time = now
            self._unlink(name, obj.attached_to)
            new_pose = obj.pose if checked is None else pose_from(*checked)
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
            value = check_priority(priority, f"object {name!r}")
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
            base_checked = check_pose(pose, f"pose of {what}")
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
                poses[hand] = pose_from(*check_pose(hand_pose, f"pose of hand {hand!r}"))
            state = check_joint_state(joint_state or {}, what)
            now = self._check_time(time, f"add_agent({name!r})")
            base = pose_from(*base_checked)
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
            checked = check_pose(pose, f"pose of agent {name!r}")
            now = self._check_time(time, f"set_agent_pose({name!r})")
            old_base = transform_of(agent.pose)
            new_base = Transform(*checked)
            hand_tfs: dict[str, Transform] = {}
            for hand, hand_pose in agent.hand_poses.items():
                hand_tfs[hand] = compose(new_base, relative(old_base, transform_of(hand_pose)))
            new_agent = AgentInstance(
                name=name,
                kind=agent.kind,
                pose=pose_from(*checked),
                hands=agent.hands,
                joint_state=agent.joint_state,
                hand_poses=MappingProxyType({h: pose_from(*tf) for h, tf in hand_tfs.items()}),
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
            checked = check_pose(pose, f"pose of hand {hand!r}")
            now = self._check_time(time, f"set_hand_pose({agent!r}, {hand!r})")
            hand_poses = dict(current.hand_poses)
            hand_poses[hand] = pose_from(*checked)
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
            update = check_joint_state(joint_state, f"agent {name!r}")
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
            key = check_relation_key(predicate, args)
            if estimate is not None and not (
                is_number(estimate) and math.isfinite(estimate) and estimate >= 0
            ):
                raise InvalidValue(
                    f"tell {relation_text(key)}: estimate {estimate!r} must be a finite number >= 0"
                )
            if confidence is not None and not (is_number(confidence) and 0.0 < confidence <= 1.0):
                raise InvalidConfidence(f"tell {relation_text(key)}", confidence)
            if not isinstance(value, bool):
                raise InvalidValue(f"tell {relation_text(key)}: value {value!r} must be True or False")
            src = check_optional_text(source, f"source of {relation_text(key)}")
            if src is None:
                raise InvalidValue(
                    f"tell {relation_text(key)}: source must name who told it (a person or an action effect)"
                )
            now = self._check_time(time, f"tell {relation_text(key)}")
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
            key = check_relation_key(predicate, args)
            if key not in self._relations:
                raise UnknownEntity(
                    relation_text(key), "relation", (relation_text(k) for k in self._relations)
                )
            self._own()
            del self._relations[key]
            self._relations_tuple = None
            self._record("relation_retracted", key[0], self._time, key[1])
            changes = self._take_pending()
        self._dispatch(changes)

    # -------------------------------------------------------------- internals
