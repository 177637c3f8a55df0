# Wipe: choose a free patch of the surface, bring the held sponge down onto it, stroke back
# and forth, lift, hold it out of the camera's way and look: the sponge still held and
# the band the strokes swept clean over at least most of one stroke's strip.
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
      strip: {type: vector3, optional: true}
    substates:
      - {name: CheckHolding, state: WaitFor}
      - {name: Patch, state: ChoosePlacement}
      - {name: Reposition, state: RepositionBase}
      - {name: Above, state: MoveHandTo}
      - {name: Lower, state: MoveHandTo}
      - {name: Strokes, state: WipeStrokes}
      - {name: Rise, state: MoveHandTo}
      - {name: After, state: CarryPose}
      - {name: Verify, state: VerifyWipe}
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
        mappings: &patch
          - {from: output.hold, to: parent.local.position}
          - {from: output.position, to: parent.local.strip}
          - {from: output.hold, to: target}
          - {from: parent.input.hand, to: hand}
      - {source: Patch, event: ChosenAbove, target: Reposition, mappings: *patch}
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
      # the held sponge out of the camera's line of sight to the band, up and out to the
      # hand's side: raised over the band it hides the middle, in the carry pose the
      # forearm hides most of it
      - source: Rise
        event: Reached
        target: After
        mappings: &after
          - {from: parent.input.hand, to: hand}
          - {value: 0.3, to: forward}
          - {value: 0.3, to: lateral}
          - {value: 1.25, to: height}
          - {value: true, to: keep_orientation}
      - {source: Rise, event: Missed, target: After, mappings: *after}
      - {source: Rise, event: failure, target: Failure}
      - source: After
        event: Reached
        target: Verify
        mappings: &verify
          - {from: parent.input.hand, to: hand}
          - {from: parent.input.tool, to: tool}
          - {from: parent.input.location, to: location}
          - {from: parent.local.strip, to: position}
      - {source: After, event: Missed, target: Verify, mappings: *verify}
      - {source: After, event: failure, target: Failure}
      - {source: Verify, event: Wiped, target: Success}
      - {source: Verify, event: NotWiped, target: Failure}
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
  - name: VerifyWipe
    behaviour: VerifyWipe
    requires: [robot]
    inputs:
      hand: str
      tool: entity
      location: entity
      position: vector3
      length: {type: float, optional: true}
      slack: {type: float, optional: true}
      min_view: {type: float, optional: true}
      floor: {type: float, optional: true}
      contrast: {type: float, optional: true}
      min_clean: {type: float, optional: true}
    outputs:
      clean: {type: float, optional: true}
