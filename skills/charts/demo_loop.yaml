# A loop of four states, one of them compound, with a guarded exit and data mapping on
# every transition: the shape of the chart the statechart benchmark runs in every engine.
chart: DemoLoop
description: Loops A -> B(B1 -> B2 -> B3) -> C -> D on 'next'; C ends the loop once lap >= limit.
states:
  - name: DemoLoop
    inputs:
      limit: {type: int, default: 1000000}
    locals:
      lap: {type: int, default: 0}
    outputs:
      laps: {type: int, optional: true}
    substates:
      - {name: A, state: Step}
      - {name: B, state: Inner}
      - {name: C, state: Step}
      - {name: D, state: Step}
      - {name: Done, kind: end}
    initial:
      target: A
      mappings: [{from: parent.local.lap, to: value}]
    transitions:
      - source: A
        event: next
        target: B
        mappings: [{from: parent.local.lap, to: value}]
      - source: B
        event: Finished
        target: C
        mappings:
          - {from: output.value, to: parent.local.lap}
          - {from: output.value, to: value}
      - source: C
        event: next
        target: D
        guard: "local.lap < input.limit"
        mappings: [{from: parent.local.lap, to: value}]
      - source: C
        event: next
        target: Done
        mappings: [{from: parent.local.lap, to: parent.output.laps}]
      - source: D
        event: next
        target: A
        mappings: [{from: parent.local.lap, to: value}]
  - name: Step
    inputs:
      value: {type: int, default: 0}
  - name: Inner
    inputs:
      value: {type: int}
    outputs:
      value: {type: int, optional: true}
    substates:
      - {name: B1, state: Step}
      - {name: B2, state: Step}
      - {name: B3, state: Step}
      - {name: Finished, kind: end}
    initial:
      target: B1
      mappings: [{from: parent.input.value, to: value}]
    transitions:
      - {source: B1, event: next, target: B2, mappings: [{from: parent.input.value, to: value}]}
      - {source: B2, event: next, target: B3, mappings: [{from: parent.input.value, to: value}]}
      - {source: B3, event: next, target: Finished}
