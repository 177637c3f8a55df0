# The OAC executor (dissertation Figures 7.19-7.20): prepare the operator's step, become
# the operator's chart through a dynamic remote state, report and learn from the outcome.
chart: OACExecutor
description: Execute one ground planning operator through the statechart its OAC names.
include: [move_platform.yaml, scan_for_object.yaml, grasp_object.yaml, place_object.yaml, open_door.yaml,
          close_door.yaml, pour.yaml, stir.yaml, hand_over.yaml, wipe.yaml]
states:
  - name: OACExecutor
    inputs:
      operator: str
      arguments: list
    locals:
      state_before: {type: list, optional: true}
      predicted: {type: list, optional: true}
    outputs:
      predicted: {type: list, optional: true}
      perceived: {type: list, optional: true}
      reason: {type: str, optional: true}
    substates:
      - {name: Prepare, state: OACPrepare}
      - {name: Action, kind: dynamic_remote, state_input: state, spread_input: inputs}
      - {name: Report, state: OACReport}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
      - {name: ObjectNotFound, kind: end}
    initial:
      target: Prepare
      mappings: [{from: parent.input.operator, to: operator}, {from: parent.input.arguments, to: arguments}]
    transitions:
      - source: Prepare
        event: Prepared
        target: Action
        mappings:
          - {from: output.statechart, to: state}
          # the step's arguments under the chart's input names (the operator's `inputs` in
          # its data file); Action spreads them into the chart's inputs
          - {from: output.skill_inputs, to: inputs}
          - {from: output.state_before, to: parent.local.state_before}
          - {from: output.predicted, to: parent.local.predicted}
      - {source: Prepare, event: Invalid, target: Failure, mappings: [{from: output.reason, to: parent.output.reason}]}
      - {source: Prepare, event: failure, target: Failure}
      - source: Action
        event: Success
        target: Report
        mappings: &report
          - {value: Success, to: outcome}
          - {from: parent.input.operator, to: operator}
          - {from: parent.input.arguments, to: arguments}
          - {from: parent.local.state_before, to: state_before}
          - {from: parent.local.predicted, to: predicted}
      - source: Action
        event: Failure
        target: Report
        mappings:
          - {value: Failure, to: outcome}
          - {from: parent.input.operator, to: operator}
          - {from: parent.input.arguments, to: arguments}
          - {from: parent.local.state_before, to: state_before}
          - {from: parent.local.predicted, to: predicted}
      - source: Action
        event: ObjectNotFound
        target: Report
        mappings:
          - {value: ObjectNotFound, to: outcome}
          - {from: parent.input.operator, to: operator}
          - {from: parent.input.arguments, to: arguments}
          - {from: parent.local.state_before, to: state_before}
          - {from: parent.local.predicted, to: predicted}
      # the chart could not run (an input it lacks, a state that raised): the error says why
      - source: Action
        event: failure
        target: Report
        mappings:
          - {value: Failure, to: outcome}
          - {from: event.error, to: error}
          - {from: parent.input.operator, to: operator}
          - {from: parent.input.arguments, to: arguments}
          - {from: parent.local.state_before, to: state_before}
          - {from: parent.local.predicted, to: predicted}
      - {source: Report, event: Success, target: Success, mappings: &out [{from: output.perceived, to: parent.output.perceived}, {from: parent.local.predicted, to: parent.output.predicted}]}
      # a failure's reason (which state of the operator's chart failed, and why) goes out for the monitor
      - source: Report
        event: Failure
        target: Failure
        mappings: &failed
          - {from: output.perceived, to: parent.output.perceived}
          - {from: parent.local.predicted, to: parent.output.predicted}
          - {from: output.reason, to: parent.output.reason}
      - {source: Report, event: ObjectNotFound, target: ObjectNotFound, mappings: *failed}
      - {source: Report, event: failure, target: Failure}
  - name: OACPrepare
    behaviour: OACPrepare
    requires: [robot]
    inputs:
      operator: str
      arguments: list
    outputs:
      statechart: {type: str, optional: true}
      skill_inputs: {type: dict, optional: true}
      state_before: {type: list, optional: true}
      predicted: {type: list, optional: true}
      reason: {type: str, optional: true}
  - name: OACReport
    behaviour: OACReport
    requires: [robot]
    inputs:
      operator: str
      arguments: list
      outcome: str
      state_before: list
      predicted: list
      error: {type: str, optional: true}
    outputs:
      perceived: {type: list, optional: true}
      reason: {type: str, optional: true}
