# The plan execution of the task execution monitor (the dissertation's PlanExecution,
# §6.7, Figure 6.7): resolve the goal's symbols, plan, then for each step check its
# preconditions on the current memory, execute it, verify its observable effects, and
# recover when the world disagrees: climb the recovery ladder (look again and verify again,
# the other hand, re-approach, replan, replace; executive/monitor/recovery.py).
# The behaviours are registered by executive.monitor.chart; every state's work runs in its
# on_enter and ends with the event that picks the next state.
chart: PlanExecution
description: Resolve, plan, and per step check, execute, verify; recover by replanning within a bound.
states:
  - name: PlanExecution
    substates:
      - {name: Resolve, state: ResolveSymbols}
      - {name: Plan, state: MakePlan}
      - {name: Check, state: CheckPreconditions}
      - {name: Execute, state: ExecuteStep}
      - {name: Verify, state: VerifyEffects}
      - {name: Recover, state: Recover}
      - {name: Succeeded, kind: end}
      - {name: Failed, kind: end}
      - {name: Stopped, kind: end}
    initial: {target: Resolve}
    transitions:
      - {source: Resolve, event: resolved, target: Plan}
      - {source: Resolve, event: unresolvable, target: Failed}
      - {source: Resolve, event: stop, target: Stopped}
      - {source: Plan, event: planned, target: Check}
      - {source: Plan, event: achieved, target: Succeeded}
      - {source: Plan, event: no_plan, target: Failed}
      - {source: Plan, event: lost, target: Recover}
      - {source: Plan, event: stop, target: Stopped}
      - {source: Check, event: applicable, target: Execute}
      - {source: Check, event: done, target: Succeeded}
      - {source: Check, event: inapplicable, target: Recover}
      - {source: Check, event: incomplete, target: Recover}
      - {source: Check, event: stop, target: Stopped}
      - {source: Execute, event: executed, target: Verify}
      - {source: Execute, event: failed, target: Recover}
      - {source: Execute, event: not_found, target: Recover}
      - {source: Execute, event: stop, target: Stopped}
      - {source: Verify, event: confirmed, target: Check}
      - {source: Verify, event: mismatch, target: Recover}
      - {source: Verify, event: stop, target: Stopped}
      - {source: Recover, event: replan, target: Plan}
      - {source: Recover, event: repaired, target: Check}
      - {source: Recover, event: reverify, target: Verify}
      - {source: Recover, event: give_up, target: Failed}
      - {source: Recover, event: stop, target: Stopped}
  - {name: ResolveSymbols, behaviour: ResolveSymbols, requires: [monitor]}
  - {name: MakePlan, behaviour: MakePlan, requires: [monitor]}
  - {name: CheckPreconditions, behaviour: CheckPreconditions, requires: [monitor]}
  - {name: ExecuteStep, behaviour: ExecuteStep, requires: [monitor]}
  - {name: VerifyEffects, behaviour: VerifyEffects, requires: [monitor]}
  - {name: Recover, behaviour: Recover, requires: [monitor]}
