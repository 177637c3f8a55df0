# GraspObject, after the dissertation's Figure 7.15: localize, select the arm, reposition
# the base, open, pre-grasp, approach, visual servo, close, lift, carry, verify.
# A class whose object model grasps from above (the salad bowl's rim) takes the *Above
# path instead: pre-grasp above the rim point, descend, close on the rim, lift, carry
# with the hand pointing down, verify.
# Outcomes (end states): Success, Failure, ObjectNotFound.
chart: GraspObject
description: Grasp an object with one hand (side grasp, or from above where its model says so), lift it and verify the grasp.
include: [common_states.yaml]
states:
  - name: GraspObject
    inputs:
      object: entity
      hand: {type: str, default: auto}
      location: {type: entity, optional: true}
      pregrasp: {type: float, optional: true, description: distance short of the grasp point along the approach (m)}
      pregrasp_rise: {type: float, optional: true, description: extra height of the pre-grasp pose (m)}
      grasp_above: {type: float, optional: true, description: grasp point above the object's centre (m)}
      approach_speed: {type: float, optional: true}
      pregrasp_speed: {type: float, optional: true}
      servo_speed: {type: float, optional: true}
      force: {type: float, optional: true, description: squeezing force (N)}
      lift: {type: float, optional: true}
      lift_speed: {type: float, optional: true}
      descend_speed: {type: float, optional: true, description: speed of the descent onto a rim (m/s)}
      rim_force: {type: float, optional: true, description: squeezing force on a rim (N)}
      rim_above: {type: float, optional: true, description: "grasp height over the model's rim point (m; negative is deeper)"}
    locals:
      hand: {type: str, optional: true}
      position: {type: vector3, optional: true}
      offset: {type: vector3, optional: true}
      approach: {type: vector3, optional: true}
      pregrasp: {type: float, optional: true}
      descend: {type: float, optional: true}
      hand_z: {type: vector3, optional: true}
      opening: {type: float, optional: true}
      closed_at: {type: pose, optional: true}
    outputs:
      hand: {type: str, optional: true}
      position: {type: vector3, optional: true}
    substates:
      - {name: Localize, state: LocalizeObject}
      - {name: SelectArm, state: SelectArm}
      - {name: MakeRoom, state: MakeRoom}
      - {name: Reposition, state: RepositionBase}
      - {name: OpenHand, state: ShapeGripper}
      - {name: PreGrasp, state: MoveHandTo}
      - {name: Approach, state: MoveHandTo}
      - {name: Servo, state: VisualServo}
      - {name: Close, state: ShapeGripper}
      - {name: Lift, state: MoveHandTo}
      - {name: Carry, state: CarryPose}
      - {name: Verify, state: VerifyGrasp}
      - {name: Withdraw, state: Withdraw}
      - {name: MakeRoomAbove, state: MakeRoom}
      - {name: RepositionAbove, state: RepositionBase}
      - {name: OpenAbove, state: ShapeGripper}
      - {name: PreGraspAbove, state: MoveHandTo}
      - {name: Descend, state: MoveHandTo}
      - {name: CloseRim, state: ShapeGripper}
      - {name: LiftAbove, state: MoveHandTo}
      - {name: CarryAbove, state: CarryPose}
      - {name: ReleaseAbove, state: ShapeGripper}
      - {name: RetractAbove, state: MoveHandTo}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
      - {name: ObjectNotFound, kind: end}
    initial:
      target: Localize
      mappings: [{from: parent.input.object, to: object}]
    transitions:
      - source: Localize
        event: Found
        target: SelectArm
        mappings:
          - {from: output.position, to: parent.local.position}
          - {from: output.position, to: target}
          - {from: parent.input.hand, to: hand}
          - {from: parent.input.object, to: object}
          - {from: parent.input.grasp_above, to: above}
          - {from: parent.input.location, to: location}
          - {from: parent.input.rim_above, to: rim_above}
      - {source: Localize, event: NotFound, target: ObjectNotFound}
      - {source: Localize, event: failure, target: Failure}
      - source: SelectArm
        event: Selected
        target: MakeRoom
        mappings:
          - {from: output.hand, to: parent.local.hand}
          - {from: output.grasp, to: parent.local.position}
          - {from: output.offset, to: parent.local.offset}
          - {from: output.opening, to: parent.local.opening}
          - {from: output.hand, to: hand}
      - source: SelectArm
        event: SelectedAbove
        target: MakeRoomAbove
        mappings:
          - {from: output.hand, to: parent.local.hand}
          - {from: output.grasp, to: parent.local.position}
          - {from: output.offset, to: parent.local.offset}
          - {from: output.approach, to: parent.local.approach}
          - {from: output.pregrasp, to: parent.local.pregrasp}
          - {from: output.descend, to: parent.local.descend}
          - {from: output.hand_z, to: parent.local.hand_z}
          - {from: output.opening, to: parent.local.opening}
          - {from: output.hand, to: hand}
      # the other hand, if it carries something, moves aside first; then the base steps
      - source: MakeRoom
        event: Done
        target: Reposition
        mappings: [{from: parent.local.hand, to: hand}, {from: parent.local.position, to: target}, {from: parent.input.location, to: location}]
      - {source: MakeRoom, event: failure, target: Failure}
      - source: MakeRoomAbove
        event: Done
        target: RepositionAbove
        mappings: [{from: parent.local.hand, to: hand}, {from: parent.local.position, to: target}, {from: parent.input.location, to: location}]
      - {source: MakeRoomAbove, event: failure, target: Failure}
      - {source: SelectArm, event: NoHandFree, target: Failure}
      - {source: SelectArm, event: failure, target: Failure}
      # the hand opens only as wide as the object needs: fully open, its fingers struck neighbours
      - source: Reposition
        event: Done
        target: OpenHand
        mappings: [{from: parent.local.hand, to: hand}, {value: open, to: shape}, {from: parent.local.opening, to: width}, {value: true, to: tare}]
      - {source: Reposition, event: OutOfReach, target: Failure}
      - {source: Reposition, event: Blocked, target: Failure}
      - {source: Reposition, event: failure, target: Failure}
      - source: OpenHand
        event: Opened
        target: PreGrasp
        mappings:
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.position, to: target}
          - {from: parent.input.pregrasp, to: back}
          - {from: parent.input.pregrasp_rise, to: up}
          - {from: parent.input.approach_speed, to: speed}
      - {source: OpenHand, event: failure, target: Failure}
      - source: PreGrasp
        event: Reached
        target: Approach
        mappings:
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.position, to: target}
          - {from: parent.input.pregrasp, to: back}
          - {from: parent.input.grasp_above, to: up}
          - {from: parent.input.pregrasp_speed, to: speed}
      - {source: PreGrasp, event: Missed, target: Withdraw, mappings: &withdraw [{from: parent.local.hand, to: hand}]}
      - {source: PreGrasp, event: failure, target: Withdraw, mappings: *withdraw}
      - source: Approach
        event: Reached
        target: Servo
        mappings:
          - {from: parent.local.hand, to: hand}
          - {from: parent.input.object, to: object}
          - {from: parent.local.position, to: target}
          - {from: parent.local.offset, to: offset}
          - {from: parent.input.grasp_above, to: above}
          - {from: parent.input.servo_speed, to: speed}
      - {source: Approach, event: Missed, target: Withdraw, mappings: *withdraw}
      - {source: Approach, event: failure, target: Withdraw, mappings: *withdraw}
      - source: Servo
        event: Reached
        target: Close
        mappings:
          - {from: output.position, to: parent.local.position}
          - {from: parent.local.hand, to: hand}
          - {value: close, to: shape}
          - {from: parent.input.force, to: force}
      - {source: Servo, event: Lost, target: Withdraw, mappings: *withdraw}
      - {source: Servo, event: Missed, target: Withdraw, mappings: *withdraw}
      - {source: Servo, event: failure, target: Withdraw, mappings: *withdraw}
      - source: Close
        event: Holding
        target: Lift
        mappings:
          - {from: output.closed_at, to: parent.local.closed_at}
          - {from: parent.local.hand, to: hand}
          - {value: true, to: relative}
          - {value: true, to: keep_orientation}
          - {from: parent.input.lift, to: up}
          - {from: parent.input.lift_speed, to: speed}
      - {source: Close, event: Empty, target: Withdraw, mappings: *withdraw}
      - {source: Close, event: failure, target: Withdraw, mappings: *withdraw}
      - {source: Lift, event: Reached, target: Carry, mappings: &carry [{from: parent.local.hand, to: hand}, {from: parent.input.location, to: location}]}
      - {source: Lift, event: Missed, target: Carry, mappings: *carry}
      - {source: Lift, event: failure, target: Withdraw, mappings: *withdraw}
      - {source: Carry, event: Reached, target: Verify, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.object, to: object}, {from: parent.local.closed_at, to: closed_at}]}
      - {source: Carry, event: Missed, target: Verify, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.object, to: object}, {from: parent.local.closed_at, to: closed_at}]}
      - {source: Carry, event: failure, target: Withdraw, mappings: *withdraw}
      - source: Verify
        event: Holding
        target: Success
        mappings:
          - {from: parent.local.hand, to: parent.output.hand}
          - {from: parent.local.position, to: parent.output.position}
      - {source: Verify, event: Lost, target: Withdraw, mappings: *withdraw}
      - {source: Verify, event: failure, target: Withdraw, mappings: *withdraw}
      # every failure after the hand moved ends here: the hand out of the furniture, open, tucked
      - {source: Withdraw, event: Withdrawn, target: Failure}
      - {source: Withdraw, event: Missed, target: Failure}
      - {source: Withdraw, event: failure, target: Failure}
      # -- the grasp from above (object model's approach points down) --------------------
      - source: RepositionAbove
        event: Done
        target: OpenAbove
        mappings: [{from: parent.local.hand, to: hand}, {value: open, to: shape}, {from: parent.local.opening, to: width}, {value: true, to: tare}]
      - {source: RepositionAbove, event: OutOfReach, target: Failure}
      - {source: RepositionAbove, event: Blocked, target: Failure}
      - {source: RepositionAbove, event: failure, target: Failure}
      - source: OpenAbove
        event: Opened
        target: PreGraspAbove
        mappings:
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.position, to: target}
          - {from: parent.local.approach, to: approach}
          - {from: parent.local.hand_z, to: hand_z}
          - {from: parent.local.pregrasp, to: back}
          - {from: parent.input.approach_speed, to: speed}
      - {source: OpenAbove, event: failure, target: Failure}
      - source: PreGraspAbove
        event: Reached
        target: Descend
        mappings:
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.position, to: target}
          - {from: parent.local.approach, to: approach}
          - {from: parent.local.hand_z, to: hand_z}
          - {from: parent.local.descend, to: up}
          - {from: parent.input.descend_speed, to: speed}
      - {source: PreGraspAbove, event: Missed, target: Withdraw, mappings: *withdraw}
      - {source: PreGraspAbove, event: failure, target: Withdraw, mappings: *withdraw}
      - source: Descend
        event: Reached
        target: CloseRim
        mappings:
          - {from: parent.local.hand, to: hand}
          - {value: close, to: shape}
          - {from: parent.input.rim_force, to: force}
      - {source: Descend, event: Missed, target: RetractAbove, mappings: [{from: parent.local.hand, to: hand}, {value: true, to: relative}, {value: true, to: keep_orientation}, {from: parent.local.pregrasp, to: up}]}
      - {source: Descend, event: failure, target: Withdraw, mappings: *withdraw}
      - source: CloseRim
        event: Holding
        target: LiftAbove
        mappings:
          - {from: output.closed_at, to: parent.local.closed_at}
          - {from: parent.local.hand, to: hand}
          - {value: true, to: relative}
          - {value: true, to: keep_orientation}
          - {from: parent.input.lift, to: up}
          - {from: parent.input.lift_speed, to: speed}
      - {source: CloseRim, event: Empty, target: ReleaseAbove, mappings: [{from: parent.local.hand, to: hand}, {value: open, to: shape}]}
      - {source: CloseRim, event: failure, target: Withdraw, mappings: *withdraw}
      - {source: LiftAbove, event: Reached, target: CarryAbove, mappings: &carry_above [{from: parent.local.hand, to: hand}, {from: parent.local.approach, to: approach}, {from: parent.local.hand_z, to: hand_z}, {from: parent.input.location, to: location}]}
      - {source: LiftAbove, event: Missed, target: CarryAbove, mappings: *carry_above}
      - {source: LiftAbove, event: failure, target: Withdraw, mappings: *withdraw}
      - {source: CarryAbove, event: Reached, target: Verify, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.object, to: object}, {from: parent.local.closed_at, to: closed_at}]}
      - {source: CarryAbove, event: Missed, target: Verify, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.object, to: object}, {from: parent.local.closed_at, to: closed_at}]}
      - {source: CarryAbove, event: failure, target: Withdraw, mappings: *withdraw}
      - {source: ReleaseAbove, event: Opened, target: RetractAbove, mappings: [{from: parent.local.hand, to: hand}, {value: true, to: relative}, {value: true, to: keep_orientation}, {from: parent.local.pregrasp, to: up}]}
      - {source: ReleaseAbove, event: failure, target: Withdraw, mappings: *withdraw}
      - {source: RetractAbove, event: Reached, target: Withdraw, mappings: *withdraw}
      - {source: RetractAbove, event: Missed, target: Withdraw, mappings: *withdraw}
      - {source: RetractAbove, event: failure, target: Withdraw, mappings: *withdraw}
  - name: SelectArm
    description: Choose the free hand on the object's side (or check the requested hand is free).
    behaviour: SelectArm
    requires: [robot]
    inputs:
      hand: str
      target: vector3
      object: entity
      above: {type: float, default: 0.0}
      min_grasp_height: {type: float, optional: true}
      min_top_width: {type: float, optional: true}
      max_side_height: {type: float, optional: true}
      rim_above: {type: float, default: 0.0}
      top_clearance: {type: float, optional: true}
      lying_tilt: {type: float, optional: true}
      lying_step: {type: float, optional: true}
      lying_end_keep: {type: float, optional: true}
      finger_margin: {type: float, optional: true}
      opening_margin: {type: float, optional: true}
      default_pregrasp: {type: float, optional: true}
      location: {type: entity, optional: true}
    outputs:
      hand: {type: str, optional: true}
      offset: {type: vector3, optional: true}
      grasp: {type: vector3, optional: true}
      approach: {type: vector3, optional: true}
      pregrasp: {type: float, optional: true}
      descend: {type: float, optional: true}
      hand_z: {type: vector3, optional: true}
      opening: {type: float, optional: true}
  - name: MakeRoom
    description: Move the other hand aside if it carries something, out of the grasping arm's way.
    behaviour: MakeRoom
    requires: [robot]
    inputs:
      hand: str
      forward: {type: float, optional: true}
      lateral: {type: float, optional: true}
      height: {type: float, optional: true}
      speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
  - name: VerifyGrasp
    description: The gripper still holds something after a short wait; attach the object in memory.
    behaviour: VerifyGrasp
    requires: [robot]
    inputs:
      hand: str
      object: entity
      settle: {type: float, optional: true}
      closed_at: {type: pose, optional: true, description: "the hand's pose when it closed on the object"}
