"""What perception's looks do to the working memory's beliefs.

A localization is fused with the instance it is about (a Kalman update of position and
orientation); a look's sightings are associated with instances (gated nearest neighbour
on the Mahalanobis distance, class- and colour-compatible) or start tentative ones that
are confirmed after k of n looks; an instance the camera should have seen and did not
loses existence certainty and is marked lost, kept and searchable.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Collection, Sequence

from knowledge.errors import UnknownEntity
from knowledge.geometry import Pose
from knowledge.working.association import (
    Candidate,
    Sighting,
    associate,
    compatible,
    instance_name,
    reidentify,
)
from knowledge.working.checks import check_pose, is_number
from knowledge.working.core import MemoryCore, pose_from
from knowledge.working.errors import InvalidConfidence, InvalidValue
from knowledge.working.existence import after_missed, after_seen, is_lost
from knowledge.working.fusion import (
    Fused,
    fuse_orientation,
    kalman_update,
    mahalanobis2,
    predict_static,
    sym_add,
    sym_from_matrix,
    sym_isotropic,
    sym_to_matrix,
)
from knowledge.working.instances import MotionModel, ObjectInstance, Track
from knowledge.working.transforms import Transform, relative

__all__ = ["Perceiving"]

logger = logging.getLogger(__name__)


class Perceiving(MemoryCore):
    """The working memory's updates from perception: localize, observe, not_seen, lose."""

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
            if not (is_number(confidence) and 0.0 < confidence <= 1.0):
                raise InvalidConfidence(f"localize({name!r})", confidence)
            z, q_meas = check_pose(pose, f"localization of object {name!r}")
            now = self._check_time(time, f"localize({name!r})")
            if variance is not None and not (
                is_number(variance) and math.isfinite(variance) and variance > 0.0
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
                pose_from(fused.mean, q_new),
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
        a bowl is believed), which glances do not count against the bowl; decaying slowly,
        the skill would look again and again at a spot that has already answered.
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

        A recognizer that confuses a class (a bowl seen as a plate) reports the object
        where it is, at half its confidence, and not also as itself. Such a sighting starts
        no instance (a tentative plate at the bowl's spot would be seen as often as the
        confusion recurs, and over a long run confirmed); it is counted as a sighting of
        the instance it overlaps, without fusing its class or pose.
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

        Why: a tentative instance is made when a sighting falls outside its object's gate
        (an object seen where it was set down while its belief is still at the hand); once
        the belief catches up, both stand on one spot, and the second would be confirmed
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
