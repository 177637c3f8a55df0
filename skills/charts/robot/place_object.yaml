# PlaceObject: choose a free spot, step the base, hold the object above it, lower it,
# let go, withdraw, tuck, and verify by looking. Outcomes: Success, Failure. The held
# object is lifted first when it must pass over taller neighbours on its way in.
# An object held by a grasp from above (a bowl by its rim) takes the *Above path: the
# hand keeps pointing down, lowers it, lets go and rises straight up out of the rim.
chart: PlaceObject
description: Put the object held in a hand down on a placement location.
include: [common_states.yaml]
states:
  - name: PlaceObject
    inputs:
      hand: str
      object: entity
      location: entity
      above: {type: float, optional: true, description: height above the spot before lowering (m)}
      hover: {type: float, optional: true, description: gap kept when lowering (m)}
      grasp_above: {type: float, optional: true}
      carry_speed: {type: float, optional: true}
      lower_speed: {type: float, optional: true}
      settle: {type: float, optional: true}
      withdraw: {type: float, optional: true}
      withdraw_up: {type: float, optional: true}
      rise: {type: float, optional: true, description: straight rise after letting go of a rim (m)}
      rim_above: {type: float, optional: true, description: "where a rim is held, over the model's rim point (m)"}
      above_tolerance: {type: float, optional: true, description: "how far the hover pose may be missed (m): a long object levers the hand down"}
    locals:
      position: {type: vector3, optional: true}
      hold: {type: vector3, optional: true}
      approach: {type: vector3, optional: true}
      up: {type: float, optional: true}
      lift: {type: float, optional: true}
      opening: {type: float, optional: true}
    outputs:
      position: {type: vector3, optional: true}
    substates:
      - {name: CheckHolding, state: WaitFor}
      - {name: Choose, state: ChoosePlacement}
      - {name: Stow, state: CarryPose}
      - {name: Reposition, state: RepositionBase}
      - {name: Lift, state: MoveHandTo}
      - {name: Above, state: MoveHandTo}
      - {name: Lower, state: MoveHandTo}
      - {name: Settle, state: WaitFor}
      - {name: Release, state: ShapeGripper}
      - {name: Withdraw, state: MoveHandTo}
      - {name: Rise, state: MoveHandTo}
      - {name: Tuck, state: MoveJoints}
      - {name: StowAbove, state: CarryPose}
      - {name: RepositionAbove, state: RepositionBase}
      - {name: LiftRim, state: MoveHandTo}
      - {name: AboveRim, state: MoveHandTo}
      - {name: LowerRim, state: MoveHandTo}
      - {name: SettleRim, state: WaitFor}
      - {name: ReleaseRim, state: ShapeGripper}
      - {name: RiseRim, state: MoveHandTo}
      - {name: Verify, state: VerifyPlacement}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
    initial:
      target: CheckHolding
      mappings: [{from: parent.input.hand, to: hand}, {value: gripper_holding, to: condition}, {value: 0.0, to: timeout}]
    transitions:
      - {source: CheckHolding, event: Holds, target: Choose, mappings: [{from: parent.input.object, to: object}, {from: parent.input.location, to: location}, {from: parent.input.hand, to: hand}, {from: parent.input.grasp_above, to: grasp_above}, {from: parent.input.rim_above, to: rim_above}, {from: parent.input.above, to: above}]}
      - {source: CheckHolding, event: Timeout, target: Failure}
      - {source: CheckHolding, event: failure, target: Failure}
      # the held object comes back to the carry pose (no lower than it is) before the base
      # steps: stepping with the oil bottle still reaching out over the bowl after the pour
      # hooked the bowl off the sideboard
      - source: Choose
        event: Chosen
        target: Stow
        mappings:
          - {from: output.opening, to: parent.local.opening}
          - {from: output.position, to: parent.local.position}
          - {from: output.hold, to: parent.local.hold}
          - {from: output.up, to: parent.local.up}
          - {from: output.lift, to: parent.local.lift}
          - {from: parent.input.hand, to: hand}
          - {value: true, to: keep_orientation}
          - {value: true, to: keep_height}
      - source: Choose
        event: ChosenAbove
        target: StowAbove
        mappings:
          - {from: output.position, to: parent.local.position}
          - {from: output.hold, to: parent.local.hold}
          - {from: output.up, to: parent.local.up}
          - {from: output.lift, to: parent.local.lift}
          - {from: output.approach, to: parent.local.approach}
          - {from: parent.input.hand, to: hand}
          - {value: true, to: keep_orientation}
          - {value: true, to: keep_height}
      - {source: Stow, event: Reached, target: Reposition, mappings: &reposition [{from: parent.local.hold, to: target}, {from: parent.input.hand, to: hand}, {from: parent.input.location, to: location}]}
      - {source: Stow, event: Missed, target: Reposition, mappings: *reposition}
      - {source: Stow, event: failure, target: Failure}
      - {source: StowAbove, event: Reached, target: RepositionAbove, mappings: *reposition}
      - {source: StowAbove, event: Missed, target: RepositionAbove, mappings: *reposition}
      - {source: StowAbove, event: failure, target: Failure}
      - {source: Choose, event: NoSpace, target: Failure}
      - {source: Choose, event: failure, target: Failure}
      # up first, then across: what is carried passes over its neighbours' tops
      - source: Reposition
        event: Done
        target: Lift
        mappings: &lift
          - {from: parent.input.hand, to: hand}
          - {value: true, to: relative}
          - {value: true, to: keep_orientation}
          - {from: parent.local.lift, to: up}
          - {from: parent.input.carry_speed, to: speed}
          - {from: parent.input.above_tolerance, to: tolerance}
      - source: Lift
        event: Reached
        target: Above
        mappings: &above
          - {from: parent.input.hand, to: hand}
          - {from: parent.local.hold, to: target}
          - {from: parent.local.up, to: up}
          - {from: parent.input.carry_speed, to: speed}
          - {from: parent.input.above_tolerance, to: tolerance}
      - {source: Lift, event: Missed, target: Above, mappings: *above}
      - {source: Lift, event: failure, target: Failure}
      - {source: Reposition, event: OutOfReach, target: Failure}
      - {source: Reposition, event: Blocked, target: Failure}
      - {source: Reposition, event: failure, target: Failure}
      - source: Above
        event: Reached
        target: Lower
        mappings:
          - {from: parent.input.hand, to: hand}
          - {from: parent.local.hold, to: target}
          - {from: parent.input.hover, to: up}
          - {from: parent.input.lower_speed, to: speed}
      - {source: Above, event: Missed, target: Failure}
      - {source: Above, event: failure, target: Failure}
      # Lowering ends on contact: a hand stopped short by the surface is expected.
      - {source: Lower, event: Reached, target: Settle, mappings: [{from: parent.input.settle, to: timeout}]}
      - {source: Lower, event: Missed, target: Settle, mappings: [{from: parent.input.settle, to: timeout}]}
      - {source: Lower, event: failure, target: Failure}
      - {source: Settle, event: Elapsed, target: Release, mappings: [{from: parent.input.hand, to: hand}, {value: open, to: shape}, {from: parent.local.opening, to: width}]}
      - {source: Settle, event: failure, target: Failure}
      - source: Release
        event: Opened
        target: Withdraw
        mappings:
          - {from: parent.input.hand, to: hand}
          - {value: true, to: relative}
          - {from: parent.input.withdraw, to: back}
      - {source: Release, event: failure, target: Failure}
      - source: Withdraw
        event: Reached
        target: Rise
        mappings: [{from: parent.input.hand, to: hand}, {value: true, to: relative}, {from: parent.input.withdraw_up, to: up}]
      - source: Withdraw
        event: Missed
        target: Rise
        mappings: [{from: parent.input.hand, to: hand}, {value: true, to: relative}, {from: parent.input.withdraw_up, to: up}]
      - {source: Withdraw, event: failure, target: Failure}
      - {source: Rise, event: Reached, target: Tuck, mappings: [{from: parent.input.hand, to: hand}, {value: rest, to: posture}]}
      - {source: Rise, event: Missed, target: Tuck, mappings: [{from: parent.input.hand, to: hand}, {value: rest, to: posture}]}
      - {source: Rise, event: failure, target: Failure}
      - source: Tuck
        event: Moved
        target: Verify
        mappings: &verify
          - {from: parent.input.hand, to: hand}
          - {from: parent.input.object, to: object}
          - {from: parent.input.location, to: location}
          - {from: parent.local.position, to: position}
      - {source: Tuck, event: Missed, target: Verify, mappings: *verify}
      # -- held from above (a rim) -----------------------------------------------------
      - {source: RepositionAbove, event: Done, target: LiftRim, mappings: *lift}
      - source: LiftRim
        event: Reached
        target: AboveRim
        mappings: &above_rim
          - {from: parent.input.hand, to: hand}
          - {from: parent.local.hold, to: target}
          - {from: parent.local.approach, to: approach}
          - {value: true, to: keep_orientation}  # as carried: the fingers' closing axis stays
          - {from: parent.local.up, to: up}
          - {from: parent.input.carry_speed, to: speed}
          - {from: parent.input.above_tolerance, to: tolerance}
      - {source: LiftRim, event: Missed, target: AboveRim, mappings: *above_rim}
      - {source: LiftRim, event: failure, target: Failure}
      - {source: RepositionAbove, event: OutOfReach, target: Failure}
      - {source: RepositionAbove, event: Blocked, target: Failure}
      - {source: RepositionAbove, event: failure, target: Failure}
      - source: AboveRim
        event: Reached
        target: LowerRim
        mappings:
          - {from: parent.input.hand, to: hand}
          - {from: parent.local.hold, to: target}
          - {from: parent.local.approach, to: approach}
          - {value: true, to: keep_orientation}
          - {from: parent.input.hover, to: up}
          - {from: parent.input.lower_speed, to: speed}
      - {source: AboveRim, event: Missed, target: Failure}
      - {source: AboveRim, event: failure, target: Failure}
      - {source: LowerRim, event: Reached, target: SettleRim, mappings: [{from: parent.input.settle, to: timeout}]}
      - {source: LowerRim, event: Missed, target: SettleRim, mappings: [{from: parent.input.settle, to: timeout}]}
      - {source: LowerRim, event: failure, target: Failure}
      - {source: SettleRim, event: Elapsed, target: ReleaseRim, mappings: [{from: parent.input.hand, to: hand}, {value: open, to: shape}]}
      - {source: SettleRim, event: failure, target: Failure}
      - source: ReleaseRim
        event: Opened
        target: RiseRim
        mappings: [{from: parent.input.hand, to: hand}, {value: true, to: relative}, {value: true, to: keep_orientation}, {from: parent.input.rise, to: up}]
      - {source: ReleaseRim, event: failure, target: Failure}
      - {source: RiseRim, event: Reached, target: Tuck, mappings: [{from: parent.input.hand, to: hand}, {value: rest, to: posture}]}
      - {source: RiseRim, event: Missed, target: Tuck, mappings: [{from: parent.input.hand, to: hand}, {value: rest, to: posture}]}
      - {source: RiseRim, event: failure, target: Failure}
      - {source: Tuck, event: failure, target: Failure}
      - {source: Verify, event: Placed, target: Success, mappings: [{from: parent.local.position, to: parent.output.position}]}
      - {source: Verify, event: NotPlaced, target: Failure}
      - {source: Verify, event: failure, target: Failure}
  - name: ChoosePlacement
    behaviour: ChoosePlacement
    requires: [robot]
    inputs:
      object: entity
      location: entity
      hand: str
      clearance: {type: float, optional: true}
      margin: {type: float, optional: true}
      grid: {type: float, optional: true}
      forward: {type: float, optional: true}
      lateral: {type: float, optional: true}
      default_height: {type: float, optional: true}
      wide_gap: {type: float, optional: true}
      edge_gap: {type: float, optional: true}
      hand_half_width: {type: float, optional: true}
      hand_below: {type: float, optional: true}
      arm_reach: {type: float, optional: true}
      above: {type: float, default: 0.1}
      clear_gap: {type: float, optional: true}
      grasp_above: {type: float, default: 0.0}
      rim_above: {type: float, default: 0.0}
      top_clearance: {type: float, optional: true}
      subregion_gap: {type: float, optional: true}
      max_advance: {type: float, optional: true}
      reach_slack: {type: float, optional: true}
      base_half_length: {type: float, optional: true}
      base_half_width: {type: float, optional: true}
      furniture_gap: {type: float, optional: true}
    outputs:
      position: {type: vector3, optional: true}
      hold: {type: vector3, optional: true}
      up: {type: float, optional: true}
      lift: {type: float, optional: true}
      approach: {type: vector3, optional: true}
      opening: {type: float, optional: true}
  - name: VerifyPlacement
    behaviour: VerifyPlacement
    requires: [robot]
    inputs:
      hand: str
      object: entity
      location: entity
      position: vector3
      lost_sigma: {type: float, optional: true}
      height_tolerance: {type: float, optional: true}
      max_tilt: {type: float, optional: true}
      look_time: {type: float, optional: true}
      tolerance: {type: float, optional: true}
