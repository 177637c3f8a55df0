"""The task execution monitor: one request from goal to "done" or to a reason (dissertation §6.7).

:class:`TaskMonitor` runs the PlanExecution statechart (``plan_execution.yaml``): the
goal's symbols are resolved by the replacement manager, a plan is made on the current
memory, and for each step the preconditions are checked on the current memory, the
operator runs on the robot, and its observable effects are compared with what perception
put into memory (unobservable ones are written there). When a skill fails, an effect is
missing, or a precondition no longer holds, it climbs the failed step's recovery ladder
(:mod:`executive.monitor.recovery`: look again, the other hand, re-approach, replan on the
current memory with the same goal, replace); an object gone from memory or only guessed
goes to the replacement manager first. Changes by others that do not touch the current
step are tolerated: only the step at hand is checked, and the rest of the old plan is kept
when it still reaches the goal. Every rung counts: at most ``max_replans`` per request;
then it stops with a reason a person can act on. Before each step and at each recovery,
memory's hand contents are reconciled with the gripper sensors.

Two things beyond the dissertation: goals reached earlier in the session are protected
(:mod:`executive.monitor.protection`), and each request's outcome updates the trust in
the replacement strategies (``Replacer.conclude``).

One idea: running one request's PlanExecution chart, each state's work and the recovery
ladder; the run's record (:mod:`executive.monitor.run_record`) and the wording of its
reasons (:mod:`executive.monitor.reasons`) live apart.
"""

from __future__ import annotations

import logging
import re
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace

from domains.goal.ast import And, Atom, Const, Formula, Truth, constants, to_text
from domains.goal.parser import parse_formula
from domains.planning import PlanStep
from executive.monitor.chart import EXTENSIONS, plan_execution_chart
from executive.monitor.errors import InvalidMonitorConfig, MonitorBusy
from executive.monitor.events import (
    GoalUndone,
    MonitorEvent,
    MonitorListener,
    PlanMade,
    Replanning,
    RequestFinished,
    RequestStarted,
    StepStarted,
)
from executive.monitor.outcomes import (
    CauseKind,
    Execution,
    PlanRecord,
    Replan,
    ReplanReason,
    RequestResult,
    StepOutcome,
)
from executive.monitor.protection import GoalLedger, Undone
from executive.monitor.protocols import PlanAnswer, Planner, Replacer, StepExecutor, SymbolicState
from executive.monitor.reasons import (
    failure_names,
    give_up_reason,
    no_plan_names,
    no_plan_reason,
    stopped_reason,
)
from executive.monitor.recovery import RecoveryActions, Rung, ladder_for, step_key
from executive.monitor.run_record import Failure, RunRecord
from executive.replacement.errors import ReplacementFailed
from knowledge.prior.naming import spoken
from skills.statechart import Interpreter, Services

__all__ = ["MonitorConfig", "RequestResult", "TaskMonitor"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class MonitorConfig:
    """How the monitor recovers.

    Attributes:
        max_replans: replans allowed per request (>= 0).
        protect_goals: keep goals reached earlier in the session.
        repair: climb the recovery ladder (look again, other hand, re-approach) before calling
            the planner, keeping the rest of the old plan when it still reaches the goal;
            False: every failure goes to the planner (the dissertation's monitor).
        ladders: failure kind -> rungs, instead of :data:`executive.monitor.recovery.LADDERS`.
    """

    max_replans: int = 5
    protect_goals: bool = True
    repair: bool = True
    ladders: Mapping[ReplanReason, tuple[Rung, ...]] | None = None

    def __post_init__(self) -> None:
        if (
            not isinstance(self.max_replans, int)
            or isinstance(self.max_replans, bool)
            or self.max_replans < 0
        ):
            raise InvalidMonitorConfig("max_replans", self.max_replans, "an integer >= 0")


class TaskMonitor:
    """Executes requests with monitoring and bounded replanning.

    Args:
        planner: plans on the current memory.
        executor: runs one operator on the robot (the OAC executor).
        state: the symbolic state of the current memory (checks, unobservable effects).
        replacer: the symbol replacement manager (None: goals are planned as given).
        config: recovery settings.
        ledger: goals reached earlier in this session (shared by the session's requests).
    """

    def __init__(
        self,
        *,
        planner: Planner,
        executor: StepExecutor,
        state: SymbolicState,
        replacer: Replacer | None = None,
        config: MonitorConfig | None = None,
        ledger: GoalLedger | None = None,
    ) -> None:
        self.planner = planner
        self.executor = executor
        self.state = state
        self.replacer = replacer
        self.config = config or MonitorConfig()
        self.ledger = ledger if ledger is not None else GoalLedger()
        self._chart = plan_execution_chart()
        self._listeners: list[MonitorListener] = []
        self._stop = threading.Event()
        self._busy = threading.Lock()

    # -- listeners (STYLE practice 14) -------------------------------------------------------

    def subscribe(self, listener: MonitorListener) -> Callable[[], None]:
        """Call ``listener`` with every :class:`MonitorEvent`; returns the unsubscribe function."""
        self._listeners.append(listener)

        def unsubscribe() -> None:
            if listener in self._listeners:
                self._listeners.remove(listener)

        return unsubscribe

    def _notify(self, event: MonitorEvent) -> None:
        for listener in list(self._listeners):
            try:
                listener(event)
            except Exception:  # a broken display must not break the robot
                logger.exception("monitor listener %r failed on %s", listener, type(event).__name__)

    # -- control ----------------------------------------------------------------------------

    @property
    def stop_requested(self) -> bool:
        return self._stop.is_set()

    def stop(self) -> None:
        """Stop the running request safely (thread-safe; the robot stops, the request ends "stopped")."""
        self._stop.set()
        self.executor.stop()

    def _split_names(self, names: Sequence[str]) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """``names`` (deduplicated, in order) as (objects, locations): a navigation node is a
        location; the agents and their hands are neither; every other name is an object
        (a door, furniture, a class the goal needs)."""
        memory = getattr(self.state, "memory", None)
        nav = memory.prior.navigation if memory is not None else None
        actors: set[str] = set()
        if memory is not None:
            for agent in memory.working.snapshot().agents.values():
                actors.add(agent.name)
                actors.update(agent.hands)
        objects: list[str] = []
        locations: list[str] = []
        for name in dict.fromkeys(n for n in names if n):
            if name in actors:
                continue
            (locations if nav is not None and nav.has_node(name) else objects).append(name)
        return tuple(objects), tuple(locations)

    def run(
        self,
        goal: Formula | str,
        *,
        affordances: Mapping[str, Sequence[str]] | None = None,
    ) -> RequestResult:
        """Reach ``goal`` (the person's words, as a goal formula) and say how it went.

        Raises:
            MonitorBusy: another request is running on this monitor.
            GoalSyntaxError, UnknownSymbol, UnknownConstant, ...: the goal is malformed
                (nothing was executed).
        """
        if not self._busy.acquire(blocking=False):
            raise MonitorBusy()
        try:
            return self._run_locked(goal, dict(affordances or {}))
        finally:
            self._busy.release()

    def _run_locked(self, goal: Formula | str, affordances: Mapping[str, Sequence[str]]) -> RequestResult:
        self._stop.clear()
        formula = parse_formula(goal) if isinstance(goal, str) else goal
        run = RunRecord(self, formula, affordances, formula)
        t0 = time.perf_counter()
        run.emit(RequestStarted(to_text(formula)))
        interp = Interpreter(self._chart, extensions=EXTENSIONS, services=Services({"monitor": run}))
        try:
            interp.start()
        except KeyboardInterrupt:
            logger.info("interrupted: stopping the robot")
            self.executor.stop()
            interp.stop()
            if run.in_step:
                run.in_step = False
                sim = max(self.executor.now() - run.step_start, 0.0)
                run.record_step(StepOutcome.STOPPED, sim_seconds=sim, reason="interrupted (Ctrl-C)")
            run.stopped = True
            run.end(CauseKind.STOPPED, stopped_reason(run))
        if run.error is not None:
            raise run.error
        outcome = interp.outcome
        if outcome == "Stopped":
            run.stopped = True
            if run.failure_reason is None:
                run.end(CauseKind.STOPPED, stopped_reason(run))
        elif outcome not in ("Succeeded", "Failed") and not run.stopped and run.failure_reason is None:
            run.end(CauseKind.INTERNAL_ERROR, f"internal error of the plan execution: {interp.error}")
        success = outcome == "Succeeded" and not run.stopped
        if success:
            run.failure_reason = None
            run.cause = None
            self.ledger.record(run.goal)
        if self.replacer is not None:
            self.replacer.conclude(success)
        run.timings["total"] = time.perf_counter() - t0
        result = RequestResult(
            success=success,
            request=to_text(formula),
            goal=to_text(run.goal),
            replacements=tuple(run.replacements),
            questions=tuple(run.questions),
            hypotheses=tuple(run.hypotheses),
            plans=tuple(run.plans),
            steps=tuple(run.results),
            replans=tuple(run.replans),
            failure_reason=run.failure_reason,
            cause=run.cause,
            stopped=run.stopped,
            undone=tuple(run.undone),
            timings=dict(run.timings),
        )
        run.emit(RequestFinished(result))
        return result

    # -- the states' work (called by the chart's behaviours) ----------------------------------

    def do_resolve(self, run: RunRecord) -> str:
        if self.replacer is None:
            return "resolved"
        t = time.perf_counter()
        try:
            run.take_resolution(self.replacer.rewrite(run.original, run.affordances))
        except ReplacementFailed as exc:
            run.end(
                CauseKind.UNRESOLVABLE,
                f"I cannot make the goal {to_text(run.original)} plannable: {exc}",
                [exc.symbol, *sorted(constants(run.original))],
            )
            return "unresolvable"
        finally:
            run.timings["replacement"] += time.perf_counter() - t
        return "resolved"

    def _plan(self, run: RunRecord, goal: Formula) -> PlanAnswer:
        answer = self.planner.plan(goal)
        run.timings["generate"] += answer.generate_seconds
        run.timings["planning"] += answer.planning_seconds
        return answer

    def do_plan(self, run: RunRecord) -> str:
        if run.pending_replan is not None or not run.plans:
            self._drive_onto_landmark(run)
        t = time.perf_counter()
        goal = self._without_kept_conjuncts(run, run.goal)
        protected: tuple[str, ...] = ()
        undone: list[Undone] = []
        if self.config.protect_goals and self.ledger.literals:
            prot = self.ledger.protect(goal, self.state.literal_holds)
            goal, protected, undone = prot.goal, prot.protected, list(prot.undone)
        answer = self._renamed_rest(run, goal) or self._plan(run, goal)
        if not answer.solved and protected:
            plain = self._plan(run, run.goal)
            if plain.solved:
                why = f"no plan keeps it together with the new request ({answer.reason or answer.status})"
                undone.extend(Undone(p, why) for p in protected)
                goal, protected, answer = run.goal, (), plain
        seconds = time.perf_counter() - t
        self._finish_replan(run, answer.solved, repaired=answer.planner == _RENAMED)
        if not answer.solved:
            absent = self._absent_goal_symbol(run) if self.replacer is not None else None
            if absent is not None and answer.status != "timeout":
                # perception dropped an object of the goal meanwhile: replace it, then plan
                run.fail(
                    ReplanReason.OBJECT_NOT_FOUND,
                    f"no plan for {to_text(run.goal)}: {absent} is no longer in memory",
                    missing_object=absent,
                )
                return "lost"
            run.end(
                CauseKind.NO_PLAN,
                no_plan_reason(run, answer, self.state),
                no_plan_names(run, answer, self.state),
            )
            return "no_plan"
        known = {u.literal for u in run.undone}
        for u in undone:
            if u.literal not in known:
                run.undone.append(u)
                run.emit(GoalUndone(u))
                logger.info("%s", u.text())
        guessed = sorted(constants(run.goal) & self.state.guesses()) if not answer.steps else []
        if guessed:
            run.end(
                CauseKind.ONLY_GUESSED,
                f"the goal {to_text(run.goal)} holds only in my guesses: I have never seen "
                f"{', '.join(spoken(g) for g in guessed)}, and no plan makes me look for "
                f"{'it' if len(guessed) == 1 else 'them'}",
                guessed,
            )
            return "no_plan"
        why = "request" if not run.plans else (run.replans[-1].reason.value if run.replans else "replan")
        record = PlanRecord(
            tuple(str(s) for s in answer.steps),
            to_text(goal),
            why,
            answer.planner,
            seconds,
            protected,
            tuple(u.text() for u in undone),
        )
        run.plans.append(record)
        run.planned = goal
        run.steps = answer.steps
        run.index = 0
        run.emit(PlanMade(record))
        return "planned" if answer.steps else "achieved"

    def _finish_replan(self, run: RunRecord, found: bool, *, repaired: bool = False) -> None:
        pending = run.pending_replan
        if pending is None or run.failure is None:
            return
        seconds = max(time.perf_counter() - run.failure.detected - run.failure.acting, 0.0)
        done = replace(
            pending,
            seconds_to_plan=seconds,
            repaired=repaired,
            recovery_seconds=run.failure.acting,
            corrections=tuple(c.text() for c in run.corrections),
        )
        run.corrections.clear()
        run.replans.append(done)
        run.pending_replan = None
        run.emit(Replanning(done))

    def _reconcile(self, run: RunRecord) -> None:
        """Make memory's hand contents agree with the grippers before memory is trusted again."""
        if not isinstance(self.executor, RecoveryActions):
            return
        fixed = self.executor.reconcile()
        for c in fixed:
            logger.info("memory corrected: %s", c.text())
        run.corrections.extend(fixed)

    def do_check(self, run: RunRecord) -> str:
        t = time.perf_counter()
        try:
            self._reconcile(run)
            self.state.refresh()
            assert run.planned is not None
            if run.index >= len(run.steps):
                unmet = self.state.unmet_goal(self._without_kept_conjuncts(run, run.planned))
                if not unmet:
                    return "done"
                run.fail(
                    ReplanReason.GOAL_NOT_REACHED, f"the plan ran out but {', '.join(unmet)} does not hold"
                )
                return "incomplete"
            run.step_wall = time.perf_counter()
            run.step_start = self.executor.now()
            run.emit(StepStarted(len(run.plans) - 1, run.index, str(run.step)))
            superseded = self._superseded_guess(run)
            if superseded is not None:
                guess, seen = superseded
                what = f"{guess} was a guess, and {seen} of its class was seen meanwhile"
                detail = f"{run.step} cannot start: {what}"
                run.record_step(StepOutcome.PRECONDITION_FAILED, reason=detail, missing=(guess,))
                run.fail(ReplanReason.PRECONDITION_FAILED, detail, missing_object=guess)
                return "inapplicable"
            unmet = self.state.unmet_preconditions(run.step)
            if unmet:
                absent = next((a for a in run.step.args if not self.state.knows(a)), None)
                why = [u if u.endswith("no longer in memory") else f"{u} does not hold" for u in unmet]
                detail = f"{run.step} cannot start: {'; '.join(why)}"
                run.record_step(StepOutcome.PRECONDITION_FAILED, reason=detail, missing=unmet)
                run.fail(ReplanReason.PRECONDITION_FAILED, detail, missing_object=absent)
                return "inapplicable"
            return "applicable"
        finally:
            run.timings["monitoring"] += time.perf_counter() - t

    def do_execute(self, run: RunRecord) -> str:
        step = run.step
        logger.info("executing %s", step)
        run.in_step = True
        t = time.perf_counter()
        ex = self.executor.execute(step)
        run.timings["execution_wall"] += time.perf_counter() - t
        run.in_step = False
        run.timings["execution"] += ex.sim_seconds
        run.last_execution = ex
        if ex.outcome is StepOutcome.STOPPED or self._stop.is_set():
            run.record_step(StepOutcome.STOPPED, sim_seconds=ex.sim_seconds, reason=ex.reason or "stopped")
            return "stop"
        if ex.outcome is StepOutcome.SUCCESS:
            return "executed"
        detail = f"{step} failed: {ex.reason or ex.outcome.value}"
        run.record_step(ex.outcome, sim_seconds=ex.sim_seconds, reason=ex.reason or ex.outcome.value)
        if ex.outcome is StepOutcome.OBJECT_NOT_FOUND:
            run.fail(ReplanReason.OBJECT_NOT_FOUND, detail, missing_object=ex.missing_object)
            return "not_found"
        run.fail(ReplanReason.SKILL_FAILED, detail)
        return "failed"

    def do_verify(self, run: RunRecord) -> str:
        t = time.perf_counter()
        try:
            ex = run.last_execution
            sim = ex.sim_seconds if ex is not None else 0.0
            self.state.refresh()
            missing = self.state.missing_effects(run.step)
            if missing:
                detail = f"after {run.step} memory does not show {', '.join(missing)}"
                run.record_step(StepOutcome.EFFECT_MISSING, sim_seconds=sim, reason=detail, missing=missing)
                run.fail(ReplanReason.EFFECT_MISSING, detail)
                return "mismatch"
            written = self.state.write_unobservable(run.step)
            run.record_step(StepOutcome.SUCCESS, sim_seconds=sim, written=written)
            run.index += 1
            return "confirmed"
        finally:
            run.timings["monitoring"] += time.perf_counter() - t

    def do_recover(self, run: RunRecord) -> str:
        """Climb the recovery ladder of the failed step one rung (each rung taken is one replan)."""
        failure = run.failure
        assert failure is not None
        self._reconcile(run)
        if len(run.replans) >= self.config.max_replans:
            run.end(
                CauseKind.GAVE_UP,
                give_up_reason(run, self.config.max_replans, self.state),
                failure_names(failure),
                trigger=failure.reason,
                step=failure.step,
            )
            return "give_up"
        number = len(run.replans) + 1
        after = str(failure.step) if failure.step is not None else "(end of plan)"
        logger.info("replan %d: %s", number, failure.detail)

        def pending(rung: Rung | str, *, replaced: bool = False) -> None:
            name = rung.value if isinstance(rung, Rung) else rung
            run.pending_replan = Replan(
                number,
                failure.reason,
                failure.detail,
                after,
                0.0,
                replaced=replaced,
                time=failure.time,
                rung=name,
            )

        self.state.refresh()
        missing = self._absent_goal_symbol(run)
        lost = failure.missing_object
        if lost is not None and (not self.state.knows(lost) or lost in self.state.guesses()):
            missing = lost  # gone from memory, or only ever a guess: the next hypothesis, then plan
        elif failure.reason is not ReplanReason.OBJECT_NOT_FOUND and missing is None:
            missing = lost
        if self.replacer is not None and missing:
            pending(Rung.REPLACE, replaced=True)
            return self._replace(run, failure, missing)
        key = step_key(failure.step, self.state.robot_hands())
        ladder = ladder_for(failure.reason, self.config.ladders) if self.config.repair else (Rung.REPLAN,)
        while run.rungs.get(key, 0) < len(ladder):
            rung = ladder[run.rungs.get(key, 0)]
            run.rungs[key] = run.rungs.get(key, 0) + 1
            event = self._climb(run, failure, rung, pending)
            if event is not None:
                return event
        pending(Rung.REPLAN)
        return "replan"

    def _climb(
        self, run: RunRecord, failure: Failure, rung: Rung, pending: Callable[..., None]
    ) -> str | None:
        """Take ``rung`` for ``failure``: the chart's next event, or None when the rung does not apply."""
        step = failure.step
        actions = self.executor if isinstance(self.executor, RecoveryActions) else None
        if rung is Rung.REPLAN:
            pending(rung)
            return "replan"
        if rung is Rung.REPLACE:
            guesses = self.state.guesses()
            named = (failure.missing_object,) if failure.missing_object else ()
            guess = next((a for a in (*named, *(step.args if step else ())) if a in guesses), None)
            if self.replacer is None or (guess is None and not named):
                return None
            pending(rung, replaced=True)
            return self._replace(run, failure, guess or failure.missing_object)
        if rung is Rung.REPERCEIVE:
            if actions is None:
                if failure.reason not in _LOCAL or step is None:
                    return None
                return self._keep_rest(run, failure, "retry", pending)  # no sensors to ask: retry as is
            looked = step
            if looked is None and run.planned is not None:  # the plan ran out: look at the goal's things
                looked = PlanStep("look", tuple(sorted(constants(run.planned))))
            if looked is not None:
                target = looked
                self._recovery_action(run, failure, lambda: actions.reperceive(target))
            self._reconcile(run)
            if failure.reason is ReplanReason.EFFECT_MISSING:
                run.last_execution = None  # the skill's time is in the first verdict already
                pending(rung)
                self._finish_replan(run, True, repaired=True)
                return "reverify"
            if step is None:  # the plan ran out: look whether the goal holds after all
                pending(rung)
                self._finish_replan(run, True, repaired=True)
                return "repaired"
            return self._keep_rest(run, failure, rung.value, pending)
        if rung is Rung.OTHER_HAND:
            if step is None or failure.reason is not ReplanReason.SKILL_FAILED:
                return None
            hands = self.state.robot_hands()
            rest = tuple(run.steps[run.index :])
            for hand in (h for h in hands if h in step.args):
                for other in (h for h in hands if h != hand):
                    swapped = tuple(_hands_exchanged(s, hand, other) for s in rest)
                    self.state.refresh()
                    if run.planned is not None and self.state.plan_reaches(swapped, run.planned):
                        logger.info("trying %s with %s instead of %s", step, other, hand)
                        pending(rung)
                        self._finish_replan(run, True, repaired=True)
                        run.steps, run.index = swapped, 0
                        return "repaired"
            return None
        if rung is Rung.REAPPROACH:
            if actions is None or step is None or failure.reason not in _LOCAL:
                return None
            moved = self._recovery_action(run, failure, lambda: actions.reapproach(step))
            if moved is None or moved.outcome is not StepOutcome.SUCCESS:
                return None
            return self._keep_rest(run, failure, rung.value, pending)
        return None

    def _renamed_rest(self, run: RunRecord, goal: Formula) -> PlanAnswer | None:
        """After a replacement, the old plan's rest with the goal's renamed symbols, if it still works.

        A hypothesis superseded by the real instance where it was guessed (``can_of_corn``
        seen as ``corn`` on the fridge shelf) changes names, not the plan: the rest of the
        old plan with the names replaced reaches the new goal, and no planner call is needed.
        """
        pending = run.pending_replan
        if not (self.config.repair and pending is not None and pending.replaced and run.renaming is not None):
            return None
        rest = tuple(run.steps[run.index :])
        if not rest:
            return None
        names = run.renaming
        renamed = tuple(PlanStep(s.operator, tuple(names.get(a, a) for a in s.args)) for s in rest)
        self.state.refresh()
        if not self.state.plan_reaches(renamed, goal):
            return None
        if names:
            logger.info(
                "kept the rest of the plan with %s", ", ".join(f"{a} -> {b}" for a, b in names.items())
            )
        return PlanAnswer("solved", renamed, planner=_RENAMED)

    def _drive_onto_landmark(self, run: RunRecord) -> None:
        """Before the planner: a robot left between landmarks (by a failed skill) drives onto the nearest.

        The planner only knows the robot at a landmark; standing between two it finds no
        plan at all. When driving there fails, the reason for "no plan" says so.
        """
        if not isinstance(self.executor, RecoveryActions):
            return
        actions = self.executor
        moved = self._recovery_action(run, run.failure, actions.settle)
        run.stuck = None
        if moved is not None:
            logger.info("drove onto the nearest landmark before planning: %s", moved.outcome.value)
            if moved.outcome is not StepOutcome.SUCCESS:
                run.stuck = moved.reason or moved.outcome.value

    def _recovery_action(
        self, run: RunRecord, failure: Failure | None, action: Callable[[], Execution | None]
    ) -> Execution | None:
        """Run a recovery action on the robot, booking its time as robot time, not planning time."""
        t = time.perf_counter()
        ex = action()
        took = time.perf_counter() - t
        if failure is not None and ex is not None:  # None: nothing was done on the robot
            failure.acting += took
        run.timings["execution_wall"] += took
        if ex is not None:
            run.timings["execution"] += ex.sim_seconds
        return ex

    def _keep_rest(
        self, run: RunRecord, failure: Failure, rung: str, pending: Callable[..., None]
    ) -> str | None:
        """Retry: the rest of the plan from the failed step, if it still reaches the goal."""
        rest = tuple(run.steps[run.index :])
        if not rest or run.planned is None:
            return None
        self.state.refresh()
        if not self.state.plan_reaches(rest, run.planned):
            return None
        pending(rung)
        self._finish_replan(run, True, repaired=True)
        run.steps, run.index = rest, 0
        return "repaired"

    def _replace(self, run: RunRecord, failure: Failure, missing: str | None) -> str:
        """Ask the replacement manager about the missing object, then plan (replace first, plan after)."""
        assert self.replacer is not None
        t = time.perf_counter()
        try:
            name = missing or (failure.step.args[2] if failure.step and len(failure.step.args) > 2 else "")
            before = run.goal
            run.take_resolution(self.replacer.object_not_found(name, run.original, run.affordances))
            run.renaming = _renaming(before, run.goal)
        except ReplacementFailed as exc:
            self._finish_replan(run, False)
            run.end(
                CauseKind.NOT_FOUND,
                f"I could not find {spoken(missing or 'an object')} ({failure.detail}), "
                f"and I have no other idea where it could be: {exc}",
                [n for n in (name, exc.symbol) if n] + list(failure_names(failure)),
                trigger=failure.reason,
                step=failure.step,
            )
            return "give_up"
        finally:
            took = time.perf_counter() - t
            run.timings["replacement"] += took
            if run.pending_replan is not None:
                run.pending_replan = replace(run.pending_replan, replacing_seconds=took)
        return "replan"

    def _without_kept_conjuncts(self, run: RunRecord, goal: Formula) -> Formula:
        """``goal`` without the conjuncts memory still holds as told about an object it lost.

        A relation written as an unobservable effect stays true when one of its objects
        drops out of memory: the oil poured into the bowl is still in the bowl when the
        emptied bottle, knocked off the counter afterwards, is no longer seen. Without this
        the goal would name a lost instance, and the monitor would fetch and pour a second
        bottle it guesses elsewhere. What memory observes (where an object stands, what a
        hand holds) is not told this way, so a lost object's place is never kept.
        """
        parts = list(goal.args) if isinstance(goal, And) else [goal]
        rest: list[Formula] = []
        for part in parts:
            if (
                isinstance(part, Atom)
                and all(isinstance(a, Const) for a in part.args)
                and any(not self.state.knows(str(a.name)) for a in part.args)
                and self.state.told(part)
            ):
                text = to_text(part)
                if text not in run.kept:
                    run.kept.append(text)
                    logger.info(
                        "%s stays achieved: memory holds it as told, though an object of it is lost", text
                    )
                continue
            rest.append(part)
        if len(rest) == len(parts):
            return goal
        if not rest:
            return Truth(True)
        return rest[0] if len(rest) == 1 else And(tuple(rest))

    def _superseded_guess(self, run: RunRecord) -> tuple[str, str] | None:
        """(guess, seen instance) for a hypothesis the rest of the plan uses that a sighting
        of its class, named by memory, may stand for; None when the state cannot tell or there
        is none. The rest, not only the next step: the oil seen while the fridge stands open
        for the corn is worth a replan there, not after a trip to where the oil was guessed."""
        check = getattr(self.state, "superseded", None)
        if check is None or self.replacer is None or run.step is None:
            return None
        guesses = self.state.guesses()
        used = {*constants(run.goal), *(a for s in run.steps for a in s.args)}
        rest = dict.fromkeys(a for s in run.steps[run.index :] for a in s.args)
        for arg in rest:
            if arg in guesses:
                seen = check(arg, tuple(used))
                if seen is not None:
                    return arg, str(seen)
        return None

    def _absent_goal_symbol(self, run: RunRecord) -> str | None:
        """A constant of the goal that memory no longer holds (a refuted hypothesis)."""
        for name in sorted(constants(self._without_kept_conjuncts(run, run.goal))):
            if not self.state.knows(name):
                return name
        return None


#: The planner name of a plan that is the old plan's rest with renamed symbols.
_RENAMED = "repair"

_TOKEN = re.compile(r"[()]|[^\s()]+")


def _renaming(old: Formula, new: Formula) -> dict[str, str] | None:
    """Old symbol -> new symbol when ``new`` is ``old`` with some constants renamed, else None."""
    a, b = _TOKEN.findall(to_text(old)), _TOKEN.findall(to_text(new))
    if len(a) != len(b):
        return None
    names: dict[str, str] = {}
    for x, y in zip(a, b, strict=True):
        if x == y:
            continue
        if x in "()" or y in "()" or names.get(x, y) != y:
            return None
        names[x] = y
    return names


#: Failures a retry of the same step may cure (the step itself is still right).
_LOCAL = frozenset({ReplanReason.SKILL_FAILED, ReplanReason.OBJECT_NOT_FOUND})


def _hands_exchanged(step: PlanStep, old: str, new: str) -> PlanStep:
    """``step`` with the two hands exchanged (what one hand did later, the other does now)."""
    return PlanStep(step.operator, tuple(new if a == old else old if a == new else a for a in step.args))
