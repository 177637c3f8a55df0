# Stir: find the container, put the held tool's end over it, dip, circle, lift, check the
# tool is still held. `mixed` is not observable. Outcomes: Success, Failure, ObjectNotFound.
chart: Stir
description: Stir the contents of a container with the held tool.
include: [common_states.yaml]
states:
  - name: Stir
    inputs:
      hand: str
      tool: entity
      container: entity
      above: {type: float, optional: true}
      depth: {type: float, optional: true, description: height of the tool end over the container centre while stirring (m)}
      carry_speed: {type: float, optional: true}
      dip_speed: {type: float, optional: true}
      lift: {type: float, optional: true, description: how far the tool rises before the base steps and the hand crosses to the container (m)}
    locals:
      position: {type: vector3, optional: true}
    substates:
      - {name: CheckHolding, state: WaitFor}
      - {name: Localize, state: LocalizeObject}
      - {name: Point, state: ToolPoint}
      - {name: Lift, state: MoveHandTo}
      - {name: Reposition, state: RepositionBase}
      - {name: Above, state: MoveHandTo}
      - {name: Dip, state: MoveHandTo}
      - {name: Circles, state: StirCircles}
      - {name: Rise, state: MoveHandTo}
      - {name: Verify, state: WaitFor}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
      - {name: ObjectNotFound, kind: end}
    initial:
      target: CheckHolding
      mappings: [{from: parent.input.hand, to: hand}, {value: gripper_holding, to: condition}, {value: 0.0, to: timeout}]
    transitions:
      - {source: CheckHolding, event: Holds, target: Localize, mappings: [{from: parent.input.container, to: object}]}
      - {source: CheckHolding, event: Timeout, target: Failure}
      - {source: CheckHolding, event: failure, target: Failure}
      - {source: Localize, event: Found, target: Point, mappings: [{from: output.position, to: target}, {from: parent.input.hand, to: hand}, {from: parent.input.tool, to: tool}]}
      - {source: Localize, event: NotFound, target: ObjectNotFound}
      - {source: Localize, event: failure, target: Failure}
      # the carried whisk's end hangs at the bowl's rim height: up first, then the base steps
      # and the hand crosses over (crossing low, the whisk pushed the bowl 10 cm back)
      - source: Point
        event: Chosen
        target: Lift
        mappings: [{from: output.position, to: parent.local.position}, {from: parent.input.hand, to: hand}, {value: true, to: relative}, {value: true, to: keep_orientation}, {from: parent.input.lift, to: up}, {from: parent.input.carry_speed, to: speed}]
      - {source: Point, event: failure, target: Failure}
      - {source: Lift, event: Reached, target: Reposition, mappings: &reposition [{from: parent.local.position, to: target}, {from: parent.input.hand, to: hand}]}
      - {source: Lift, event: Missed, target: Reposition, mappings: *reposition}
      - {source: Lift, event: failure, target: Failure}
      - source: Reposition
        event: Done
        target: Above
        mappings: [{from: parent.input.hand, to: hand}, {from: parent.local.position, to: target}, {from: parent.input.above, to: up}, {from: parent.input.carry_speed, to: speed}]
      - {source: Reposition, event: OutOfReach, target: Failure}
      - {source: Reposition, event: Blocked, target: Failure}
      - {source: Reposition, event: failure, target: Failure}
      - source: Above
        event: Reached
        target: Dip
        mappings: [{from: parent.input.hand, to: hand}, {from: parent.local.position, to: target}, {from: parent.input.depth, to: up}, {from: parent.input.dip_speed, to: speed}]
      - {source: Above, event: Missed, target: Failure}
      - {source: Above, event: failure, target: Failure}
      - {source: Dip, event: Reached, target: Circles, mappings: [{from: parent.input.hand, to: hand}]}
      - {source: Dip, event: Missed, target: Circles, mappings: [{from: parent.input.hand, to: hand}]}
      - {source: Dip, event: failure, target: Failure}
      - source: Circles
        event: Stirred
        target: Rise
        mappings: &rise [{from: parent.input.hand, to: hand}, {from: parent.local.position, to: target}, {from: parent.input.above, to: up}, {from: parent.input.dip_speed, to: speed}]
      - {source: Circles, event: Dropped, target: Failure}
      - {source: Circles, event: failure, target: Failure}
      - {source: Rise, event: Reached, target: Verify, mappings: &verify [{from: parent.input.hand, to: hand}, {value: gripper_holding, to: condition}]}
      - {source: Rise, event: Missed, target: Verify, mappings: *verify}
      - {source: Rise, event: failure, target: Failure}
      - {source: Verify, event: Holds, target: Success}
      - {source: Verify, event: Timeout, target: Failure}
      - {source: Verify, event: failure, target: Failure}
  - name: ToolPoint
    behaviour: ToolPoint
    requires: [robot]
    inputs:
      target: vector3
      reach: {type: float, optional: true}
      pitch: {type: float, optional: true}
      hand: {type: str, optional: true}
      tool: {type: entity, optional: true}
    outputs:
      position: {type: vector3, optional: true}
  - name: StirCircles
    behaviour: StirCircles
    requires: [robot]
    inputs:
      hand: str
      radius: {type: float, optional: true}
      turns: {type: int, optional: true}
      points: {type: int, optional: true}
      pitch: {type: float, optional: true}
      speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
