"""The real parts behind the monitor's Protocols: domains planner, OAC executor, replacement manager.

:func:`build_monitor` wires them for one memory and one robot; the command line, the demo,
the scenario tests and the benchmark all use it, so they run the same loop.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from domains.errors import UnknownConstant
from domains.generate import inputs_from_memory
from domains.goal.ast import Formula
from domains.planning import PlanStep, plan_goal
from domains.providers import ProviderRegistry, default_registry
from executive.monitor.monitor import MonitorConfig, TaskMonitor
from executive.monitor.outcomes import Execution, StepOutcome
from executive.monitor.protection import GoalLedger
from executive.monitor.protocols import PlanAnswer, Resolution
from executive.monitor.recovery import Reconciled
from executive.monitor.symbolic import MemoryState
from executive.replacement import (
    Question,
    ReplacementFailed,
    Responder,
    SymbolReplacementManager,
    UnknownSymbol,
)
from executive.replacement.errors import StrategyOutcome
from knowledge.errors import is_internal
from knowledge.working.association import colour_of_name, colours_agree
from knowledge.working.instances import Track

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory
    from skills.interface import RobotInterface

__all__ = [
    "OBJECT_PARAMETERS",
    "DomainsPlanner",
    "HumanResponder",
    "OACStepExecutor",
    "ReplacementAdapter",
    "build_monitor",
]

logger = logging.getLogger(__name__)

#: operator -> the parameter naming the object an ObjectNotFound is about (in search order).
OBJECT_PARAMETERS: dict[str, tuple[str, ...]] = {
    "grasp": ("?o",),
    "place": ("?o",),
    "handover": ("?o",),
    "pour": ("?src", "?dst"),
    "stir": ("?tool", "?c"),
    "wipe": ("?sponge",),
}


class DomainsPlanner:
    """The monitor's planner: :func:`domains.plan_goal` on the current memory."""

    def __init__(
        self,
        memory: RobotMemory,
        *,
        planner: str = "auto",
        timeout: float = 30.0,
        registry: ProviderRegistry | None = None,
    ) -> None:
        self.memory = memory
        self.planner = planner
        self.timeout = timeout
        self.registry = registry if registry is not None else default_registry()

    def plan(self, goal: Formula) -> PlanAnswer:
        inputs = inputs_from_memory(self.memory, registry=self.registry)
        try:
            result = plan_goal(inputs, goal, planner=self.planner, timeout=self.timeout)
        except UnknownConstant as exc:
            # The goal was understood when the request came; since then memory lost the
            # object (perception saw it fall out of reach, or never again where it was).
            # That is a reason to stop the request, not an error of the person's input.
            return PlanAnswer(
                status="unsolvable",
                reason=f"I no longer know where the {exc.name.replace('_', ' ')} is: "
                "it is not in my memory any more",
                missing=(exc.name,),
            )
        return PlanAnswer(
            status=result.status,
            steps=tuple(result.steps),
            reason=result.reason,
            planner=result.planner,
            generate_seconds=float(result.timings.get("generate", 0.0)),
            planning_seconds=float(result.timings.get("planning", 0.0)),
            missing=tuple(result.missing),
        )


class OACStepExecutor:
    """:class:`~executive.monitor.protocols.StepExecutor` through the OAC executor chart of ``skills``.

    The chart runs like :func:`skills.library.run_chart` runs it, with one addition: a
    stop request (from :meth:`stop`, or Ctrl-C in the calling thread) breaks the chart's
    states and then stops the robot's motions, so the robot is left standing still.
    A bug in a skill state (:func:`knowledge.errors.is_internal`) is no failure of the
    step for the recovery ladder to retry: the chart stops, the robot is halted and
    :class:`~skills.errors.SkillCrashed` is raised (``TaskMonitor.run`` raises it again:
    the request ends as a failure inside taskexec, status 1 on the command line).

    Args:
        robot: the robot (``sim.SimRobot`` or a real backend).
        wall_timeout: wall-clock bound per operator [s]; a chart still running then is
            stopped and reported as a failure.
        restore_base: after a manipulation step that moved the base off its landmark,
            drive back to it (see :meth:`_restore_base`).
        approach_receiver: drive to the person before a hand-over (see
            :meth:`_approach_receiver`).
    """

    def __init__(
        self,
        robot: RobotInterface,
        *,
        wall_timeout: float = 120.0,
        restore_base: bool = True,
        approach_receiver: bool = True,
    ) -> None:
        from skills.library import executor_chart, skill_extensions

        self.robot = robot
        self.wall_timeout = wall_timeout
        self.restore_base = restore_base
        self.approach_receiver = approach_receiver
        self._ext = skill_extensions()
        self._chart = executor_chart(self._ext)
        self._stop = threading.Event()

    def now(self) -> float:
        return float(self.robot.now())

    def stop(self) -> None:
        self._stop.set()

    def execute(self, step: PlanStep) -> Execution:
        self._stop.clear()
        approach = self._approach_receiver(step)
        if approach is not None and approach.outcome is not StepOutcome.SUCCESS:
            return Execution(
                approach.outcome, approach.sim_seconds, f"could not reach the person: {approach.reason}"
            )
        ex = self._run(step)
        if approach is not None:
            ex = Execution(ex.outcome, ex.sim_seconds + approach.sim_seconds, ex.reason, ex.missing_object)
        if ex.outcome is StepOutcome.STOPPED or not self.restore_base:
            return ex
        back = self._restore_base(step)
        if back is None:
            return ex
        total = ex.sim_seconds + back.sim_seconds
        if ex.outcome is StepOutcome.SUCCESS and back.outcome is not StepOutcome.SUCCESS:
            return Execution(back.outcome, total, f"could not return to the landmark: {back.reason}")
        return Execution(ex.outcome, total, ex.reason, ex.missing_object)

    def _run(self, step: PlanStep) -> Execution:
        from skills.clock import RobotClock
        from skills.errors import SkillCrashed
        from skills.library import SIM_PROFILE, skill_profiles
        from skills.statechart import Interpreter, Services
        from skills.states import ROBOT_SERVICE

        clock = RobotClock(self.robot)
        it = Interpreter(
            self._chart,
            extensions=self._ext,
            clock=clock,
            profiles=skill_profiles(),
            profile=SIM_PROFILE,
            services=Services({ROBOT_SERVICE: self.robot}),
            fatal=is_internal,
        )
        s0, t0 = self.robot.now(), time.perf_counter()
        stopped = False
        try:
            it.start({"operator": step.operator, "arguments": list(step.args)})
            while not it.wait(0.02):
                clock.fire_due()
                if self._stop.is_set() or time.perf_counter() - t0 > self.wall_timeout:
                    stopped = self._stop.is_set()
                    break
        except KeyboardInterrupt:
            self._halt(it)
            raise
        if not it.finished or it.exception is not None:
            self._halt(it)
        if it.exception is not None:
            raise SkillCrashed(self._chart.name, f"{step}: {it.error}") from it.exception
        sim = max(float(self.robot.now() - s0), 0.0)
        if stopped:
            return Execution(StepOutcome.STOPPED, sim, "stopped on request")
        outcome = it.outcome or "Aborted"
        reason = str(it.outputs.get("reason") or it.error or "")
        if outcome == "Success":
            return Execution(StepOutcome.SUCCESS, sim)
        if outcome == "ObjectNotFound":
            missing = self._missing_object(step, reason)
            return Execution(StepOutcome.OBJECT_NOT_FOUND, sim, reason or f"{missing} not found", missing)
        if outcome == "Aborted" and not reason:
            reason = f"{step.operator} did not finish within {self.wall_timeout:g} s"
        return Execution(StepOutcome.FAILURE, sim, reason or f"{step.operator} {outcome.lower()}")

    def _approach_receiver(self, step: PlanStep) -> Execution | None:
        """Before a hand-over, drive to the landmark nearest the person receiving it.

        The kitchen operators' ``handover`` only asks for ``(robotAt ?r ?l)`` at *some*
        location, so a plan may hand over at the fridge while the person sits at the
        table; the skill itself can only step the base a little. Returns None when the
        robot already stands at that landmark (or the step is no hand-over).
        """
        from domains.providers.base import ProviderConfig
        from skills.oac import operator_spec

        if step.operator != "handover" or not self.approach_receiver:
            return None
        spec = operator_spec(self.robot, step.operator)
        binding = {p.name: a for p, a in zip(spec.parameters, step.args, strict=True)}
        person = binding.get("?human")
        working = self.robot.memory.working
        if person is None or person not in {a.name for a in working.snapshot().agents.values()}:
            return None
        px, py = (float(v) for v in working.agent(person).pose.position[:2])
        nav = self.robot.memory.prior.navigation
        landmark = min(nav.landmarks(), key=lambda n: math.hypot(n.x - px, n.y - py))
        x, y, _ = self.robot.base_pose()
        if math.hypot(x - landmark.x, y - landmark.y) <= ProviderConfig().robot_at_distance:
            return None
        logger.info("%s: driving to %s, where %s is, first", step, landmark.name, person)
        here = binding.get("?l", landmark.name)
        return self._run(PlanStep("move", (self.robot.name, here, landmark.name)))

    def _restore_base(self, step: PlanStep) -> Execution | None:
        """Drive back to the step's landmark when the skill's base corrections left it.

        Manipulation skills step the base towards the object (``RepositionBase``); the
        operator's prediction keeps ``(robotAt ?r ?l)``, and the planner's next ``move``
        needs it, so the executor restores it. Returns None when nothing had to be done.
        """
        from domains.providers.base import ProviderConfig
        from skills.oac import operator_spec

        if step.operator == "move":
            return None
        spec = operator_spec(self.robot, step.operator)
        binding = {p.name: a for p, a in zip(spec.parameters, step.args, strict=True)}
        place = binding.get("?l")
        if place is None or "robotAt" not in spec.precondition:
            return None
        nav = self.robot.memory.prior.navigation
        node = nav.node(place)
        landmark = node if node.node_type == "landmark" or node.landmark is None else nav.node(node.landmark)
        x, y, _ = self.robot.base_pose()
        if math.hypot(x - landmark.x, y - landmark.y) <= 0.6 * ProviderConfig().robot_at_distance:
            return None
        logger.info(
            "%s left the base %.2f m from %s: driving back",
            step,
            math.hypot(x - landmark.x, y - landmark.y),
            landmark.name,
        )
        back = self._run(PlanStep("move", (self.robot.name, landmark.name, landmark.name)))
        if back.outcome is not StepOutcome.SUCCESS:
            logger.warning("could not drive back to %s after %s: %s", landmark.name, step, back.reason)
        return back

    # -- the recovery ladder's actions (executive.monitor.recovery.RecoveryActions) -----------

    #: [m] a memory object this close to a holding gripper is taken to be the one it holds.
    held_radius: float = 0.15
    #: [m^2] position variance of an object memory lost track of (it fell: where to is unknown).
    lost_variance: float = 1.0
    #: [s] how long to look during a recovery.
    look_seconds: float = 1.0
    #: [m] where the robot looks for a dropped object: the floor, and this far below the hand.
    floor_height: float = 0.05
    below_hand: float = 0.35

    def reconcile(self) -> tuple[Reconciled, ...]:
        """Make memory's hand contents agree with the grippers' sensors.

        An object memory has in a hand whose gripper senses empty fell or was taken: it is
        released in memory, at the hand with a large position uncertainty (so the next
        sighting replaces the guess rather than being averaged with it), and the robot
        looks down below the hand. A gripper that holds something while memory has that
        hand empty holds the object memory has nearest to it (within ``held_radius``).
        Nothing is written that the sensors contradict, and a reading that is neither
        holding nor empty (one pad pressed) changes nothing.
        """
        working = self.robot.memory.working
        out: list[Reconciled] = []
        for hand in self.robot.hands:
            reading = self.robot.gripper(hand)
            held = working.attached_to(hand)
            (hx, hy, hz), _ = self.robot.hand_pose(hand)
            if held and reading.empty:
                for name in held:
                    working.let_go(name, (hx, hy, hz), self.lost_variance, self.robot.memory_time())
                    out.append(Reconciled(hand, name, "released"))
                self._look((hx, hy, self.floor_height))
                self._look((hx, hy, max(hz - self.below_hand, self.floor_height)))
            elif reading.holding and not held:
                near = [
                    (math.dist(o.pose.position, (hx, hy, hz)), o.name)
                    for o in working.objects()
                    if o.attached_to is None and o.hypothesis_source is None
                ]
                near = [n for n in near if n[0] <= self.held_radius]
                if near:
                    name = min(near)[1]
                    working.attach(name, hand, self.robot.memory_time())
                    out.append(Reconciled(hand, name, "held"))
        return tuple(out)

    def _look(self, point: Sequence[float]) -> float:
        """Turn the head to ``point`` and perceive; returns the robot time it took [s]."""
        t0 = self.robot.now()
        self.robot.look_at([float(v) for v in point])
        self.robot.perceive(self.look_seconds)
        return float(self.robot.now() - t0)

    def reperceive(self, step: PlanStep) -> Execution:
        """Look at ``step``'s objects and doors where memory has them: the retry starts from fresh poses."""
        working = self.robot.memory.working
        scenario = getattr(self.robot.memory, "scenario", None)
        doors = {d.name for d in scenario.world.doors} if scenario is not None else set()
        hands = set(self.robot.hands)
        t0 = self.robot.now()
        for arg in step.args:
            if arg in doors:
                self._look(self.robot.perceive_door(arg).handle)
            elif arg not in hands and working.has_object(arg):
                obj = working.object(arg)
                if obj.attached_to is None:
                    self._look(tuple(float(v) for v in obj.pose.position))
        return Execution(StepOutcome.SUCCESS, max(float(self.robot.now() - t0), 0.0))

    def reapproach(self, step: PlanStep) -> Execution | None:
        """Drive onto ``step``'s landmark again (realigning the base), for a retry from a fresh stance."""
        from skills.oac import operator_spec

        if step.operator == "move":
            return None
        spec = operator_spec(self.robot, step.operator)
        binding = {p.name: a for p, a in zip(spec.parameters, step.args, strict=True)}
        place = binding.get("?l")
        if place is None:
            return None
        nav = self.robot.memory.prior.navigation
        node = nav.node(place)
        landmark = node.name if node.node_type == "landmark" or node.landmark is None else node.landmark
        logger.info("re-approaching %s before retrying %s", landmark, step)
        return self._run(PlanStep("move", (self.robot.name, landmark, landmark)))

    def settle(self) -> Execution | None:
        """Drive onto the nearest landmark when the base stands at none (a skill's base step failed)."""
        from domains.providers.base import ProviderConfig

        nav = self.robot.memory.prior.navigation
        x, y, _ = self.robot.base_pose()
        landmark = min(nav.landmarks(), key=lambda n: math.hypot(n.x - x, n.y - y))
        if math.hypot(landmark.x - x, landmark.y - y) <= 0.6 * ProviderConfig().robot_at_distance:
            return None
        logger.info("the base stands at no landmark: driving onto %s", landmark.name)
        return self._run(PlanStep("move", (self.robot.name, landmark.name, landmark.name)))

    def _halt(self, it: Any) -> None:
        """Break the chart, let the motion primitive in progress end, then stop the robot.

        A robot state's worker thread cannot be interrupted inside a motion call, and the
        simulator must not be driven from two threads, so the robot is told to stop once
        those threads (named ``run:OACExecutor/...`` by the interpreter) have returned.
        """
        it.stop()
        it.wait(2.0)
        me = threading.current_thread()
        for thread in threading.enumerate():
            if thread is not me and thread.name.startswith(f"run:{self._chart.name}"):
                thread.join(self.wall_timeout)
        try:
            self.robot.stop()
        except Exception:  # the robot must be told to stop even if a motion failed
            logger.exception("robot.stop() failed")

    def _missing_object(self, step: PlanStep, reason: str) -> str:
        from skills.oac import operator_spec

        spec = operator_spec(self.robot, step.operator)
        binding = {p.name: a for p, a in zip(spec.parameters, step.args, strict=True)}
        candidates = [binding[p] for p in OBJECT_PARAMETERS.get(step.operator, ()) if p in binding]
        named = [c for c in candidates if c in reason]
        return (named or candidates or [step.args[-1]])[0]


class HumanResponder:
    """The replacement manager's :class:`~executive.replacement.Responder` for non-interactive runs.

    Yes/no confirmations are answered by ``yes`` (``--yes`` / ``--no``) or, when it is
    None, by the simulated person; open questions ("where is the corn?") always go to the
    simulated person, who answers from what the scenario says they believe (possibly
    wrong, possibly "I don't know").
    """

    def __init__(self, ask: Any | None, yes: bool | None = None) -> None:
        self._ask = ask
        self.yes = yes

    def confirm(self, question: Question) -> bool:
        if self.yes is not None:
            return self.yes
        if self._ask is None:
            return False
        answer = str(self._ask(question.text)).strip().lower()
        return answer.startswith(("yes", "y", "ok", "sure"))

    def where(self, question: Question) -> str | None:
        if self._ask is None:
            return None
        answer = str(self._ask(question.text)).strip()
        return (
            None
            if not answer or "don't know" in answer.lower() or "do not know" in answer.lower()
            else answer
        )


class ReplacementAdapter:
    """:class:`~executive.monitor.protocols.Replacer` over :class:`SymbolReplacementManager`.

    On "object not found" it first asks whether perception has seen a real instance of
    the missing hypothesis's class meanwhile (the robot looked for "can_of_corn" and saw
    ``corn``): then the hypothesis is taken out of memory and the person's words are
    resolved again, which now finds that instance. Otherwise the hypothesis is refuted and
    the manager places the next one (or raises ``ReplacementFailed`` when none is left).
    """

    def __init__(self, manager: SymbolReplacementManager, memory: RobotMemory, responder: Responder) -> None:
        self.manager = manager
        self.memory = memory
        self.responder = responder

    def _resolution(self, rewrite: Any) -> Resolution:
        data = rewrite.as_dict()
        return Resolution(
            rewrite.goal, tuple(data["replacements"]), tuple(data["questions"]), tuple(data["hypotheses"])
        )

    def rewrite(self, goal: Formula, affordances: Mapping[str, Sequence[str]]) -> Resolution:
        return self._resolution(
            self.manager.rewrite(goal, self.memory, self.responder, affordances=affordances)
        )

    def object_not_found(
        self, name: str, goal: Formula, affordances: Mapping[str, Sequence[str]]
    ) -> Resolution:
        book = self.manager.hypotheses
        working = self.memory.working
        if name in book.open_names():
            if not self._supersede(name):
                self.manager.refute(name, self.memory, self.responder)
        elif working.has_object(name) and working.object(name).track is Track.LOST:
            # perception marked it lost (not where memory had it) and kept it for a search:
            # this is the search, which refutes that place and guesses the next one
            self.manager.refute(name, self.memory, self.responder)
        # Other guesses the same look may have settled: looking into the fridge for the
        # corn also shows the oil, so its guess on the counter is dropped now, not after a
        # wasted trip to the counter.
        for other in sorted(book.open_names()):
            if other != name:
                self._supersede(other)
        self.manager.observe(self.memory)
        try:
            return self.rewrite(goal, affordances)
        except UnknownSymbol as exc:
            note = f"it was not where I believed, and memory knows no other place ({exc})"
            raise ReplacementFailed(name, [StrategyOutcome("memory", name, note)]) from exc

    def _supersede(self, name: str) -> bool:
        """Drop hypothesis ``name`` when a real instance of its class has been seen; say whether."""
        working = self.memory.working
        hyp = self.manager.hypotheses.get(name)
        colour = working.object(name).colour if working.has_object(name) else colour_of_name(hyp.word)
        seen = self._seen_instances(hyp.class_name, exclude=name, colour=colour)
        if not seen:
            return False
        logger.info("hypothesis %s is superseded by %s, seen meanwhile", name, seen[0])
        if any(self._place_of(n) == hyp.location for n in seen):
            self.manager.confirm(name, self.memory)
        self.manager.adopt(hyp.word, seen[0], hyp.class_name)
        if working.has_object(name):
            working.remove_object(name)
        return True

    def _place_of(self, name: str) -> str | None:
        obj = self.memory.working.object(name)
        x, y, z = (float(v) for v in obj.pose.position)
        node = self.memory.prior.navigation.placement_containing((x, y, z))
        if node is None:
            return None
        return str(node.name)

    def _seen_instances(self, class_name: str, *, exclude: str, colour: str | None = None) -> list[str]:
        """Seen, plannable instances of ``class_name``; of ``colour`` too where both colours are
        known (a blue cup seen is no sighting of the green cup the person asked for)."""
        onto = self.memory.prior.ontology
        return sorted(
            o.name
            for o in self.memory.working.snapshot().objects.values()
            if o.hypothesis_source is None
            and o.plannable
            and o.name != exclude
            and onto.is_a(o.class_name, class_name)
            and colours_agree(o.colour, colour)
        )

    def conclude(self, success: bool) -> None:
        self.manager.conclude(self.memory)


def build_monitor(
    memory: RobotMemory,
    robot: RobotInterface,
    *,
    responder: Responder,
    config: MonitorConfig | None = None,
    manager: SymbolReplacementManager | None = None,
    ledger: GoalLedger | None = None,
    planner: str = "auto",
    planning_timeout: float = 30.0,
) -> TaskMonitor:
    """The monitor with the real planner, OAC executor, memory state and replacement manager."""
    return TaskMonitor(
        planner=DomainsPlanner(memory, planner=planner, timeout=planning_timeout),
        executor=OACStepExecutor(robot),
        state=MemoryState(memory),
        replacer=ReplacementAdapter(manager or SymbolReplacementManager(), memory, responder),
        config=config,
        ledger=ledger,
    )
