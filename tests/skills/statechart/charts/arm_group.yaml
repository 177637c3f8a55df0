# States a remote group offers in the remote-state tests.
chart: Echo
group: arm
states:
  - name: Echo
    description: Copies its input to its output and ends at once.
    inputs: {value: int}
    outputs: {value: {type: int, optional: true}}
    substates:
      - {name: Work, state: EchoWork}
      - {name: Done, kind: end}
    initial: {target: Work, mappings: [{from: parent.input.value, to: value}]}
    transitions:
      - {source: Work, event: done, target: Done, mappings: [{from: output.value, to: parent.output.value}]}
  - name: EchoWork
    behaviour: EchoWork
    inputs: {value: int}
    outputs: {value: {type: int, optional: true}}
  - name: Hang
    description: Waits for an event that never comes.
    substates:
      - {name: Wait, state: Idle}
      - {name: Done, kind: end}
    initial: Wait
    transitions:
      - {source: Wait, event: never, target: Done}
  - name: Idle
  - name: Instant
    substates: [{name: Done, kind: end}]
    initial: Done
