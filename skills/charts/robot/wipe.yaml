# Wipe: choose a free patch of the surface, bring the held sponge down onto it, stroke
# back and forth, lift, check the sponge is still held. `cleaned` is not observable.
# Outcomes: Success, Failure.
chart: Wipe
description: Wipe a surface with the held sponge.
include: [common_states.yaml, place_object.yaml]
states:
  - name: Wipe
    inputs:
      hand: str
      tool: entity
      location: entity
      above: {type: float, optional: true}
      press: {type: float, optional: true, description: grasp point height over the patch while wiping (m)}
      carry_speed: {type: float, optional: true}
      lower_speed: {type: float, optional: true}
    locals:
      position: {type: vector3, optional: true}
    substates:
      - {name: CheckHolding, state: WaitFor}
      - {name: Patch, state: ChoosePlacement}
      - {name: Reposition, state: RepositionBase}
      - {name: Above, state: MoveHandTo}
      - {name: Lower, state: MoveHandTo}
      - {name: Strokes, state: WipeStrokes}
      - {name: Rise, state: MoveHandTo}
      - {name: Verify, state: WaitFor}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
    initial:
      target: CheckHolding
      mappings: [{from: parent.input.hand, to: hand}, {value: gripper_holding, to: condition}, {value: 0.0, to: timeout}]
    transitions:
      - {source: CheckHolding, event: Holds, target: Patch, mappings: [{from: parent.input.tool, to: object}, {from: parent.input.location, to: location}, {from: parent.input.hand, to: hand}]}
      - {source: CheckHolding, event: Timeout, target: Failure}
      - {source: CheckHolding, event: failure, target: Failure}
      # the patch's `hold`: where the hand's grasp point is with the sponge standing there
      # (a sponge held from above, ChosenAbove, hangs below the hand)
      - source: Patch
        event: Chosen
        target: Reposition
        mappings: &patch [{from: output.hold, to: parent.local.position}, {from: output.hold, to: target}, {from: parent.input.hand, to: hand}]
      - {source: Patch, event: ChosenAbove, target: Reposition, mappings: *patch}
      - {source: Patch, event: NoSpace, target: Failure}
      - {source: Patch, event: failure, target: Failure}
      - source: Reposition
        event: Done
        target: Above
        mappings: [{from: parent.input.hand, to: hand}, {from: parent.local.position, to: target}, {from: parent.input.above, to: up}, {from: parent.input.carry_speed, to: speed}, {value: true, to: keep_orientation}]
      - {source: Reposition, event: OutOfReach, target: Failure}
      - {source: Reposition, event: Blocked, target: Failure}
      - {source: Reposition, event: failure, target: Failure}
      - source: Above
        event: Reached
        target: Lower
        mappings: [{from: parent.input.hand, to: hand}, {from: parent.local.position, to: target}, {from: parent.input.press, to: up}, {from: parent.input.lower_speed, to: speed}, {value: true, to: keep_orientation}]
      - {source: Above, event: Missed, target: Failure}
      - {source: Above, event: failure, target: Failure}
      - {source: Lower, event: Reached, target: Strokes, mappings: [{from: parent.input.hand, to: hand}]}
      - {source: Lower, event: Missed, target: Strokes, mappings: [{from: parent.input.hand, to: hand}]}
      - {source: Lower, event: failure, target: Failure}
      - source: Strokes
        event: Wiped
        target: Rise
        mappings: [{from: parent.input.hand, to: hand}, {from: parent.local.position, to: target}, {from: parent.input.above, to: up}, {from: parent.input.lower_speed, to: speed}, {value: true, to: keep_orientation}]
      - {source: Strokes, event: Dropped, target: Failure}
      - {source: Strokes, event: failure, target: Failure}
      - {source: Rise, event: Reached, target: Verify, mappings: &verify [{from: parent.input.hand, to: hand}, {value: gripper_holding, to: condition}]}
      - {source: Rise, event: Missed, target: Verify, mappings: *verify}
      - {source: Rise, event: failure, target: Failure}
      - {source: Verify, event: Holds, target: Success}
      - {source: Verify, event: Timeout, target: Failure}
      - {source: Verify, event: failure, target: Failure}
  - name: WipeStrokes
    behaviour: WipeStrokes
    requires: [robot]
    inputs:
      hand: str
      length: {type: float, optional: true}
      strokes: {type: int, optional: true}
      speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
