# CloseDoor (the fridge), the opening in reverse: stand where the opening's base swing
# ended (turned about the hinge to the door's angle), grasp the handle, swing the base
# back about the hinge, push the handle home with the arm, let go, tuck, drive back to the
# landmark, perceive the angle. Outcomes: Success, Failure.
chart: CloseDoor
description: Close a hinged door by its handle.
include: [open_door.yaml]
states:
  - name: CloseDoor
    inputs:
      hand: str
      door: entity
      location: {type: entity, default: fridge}
      arm_angle: {type: float, optional: true, description: angle below which the arm alone moves the door (rad)}
      close_angle: {type: float, optional: true, description: angle the handle is pushed back to (rad)}
      retract: {type: float, optional: true}
    locals:
      hand: {type: str, optional: true}
    outputs:
      angle: {type: float, optional: true}
    substates:
      - {name: ChooseHand, state: DoorHand}
      - {name: Perceive, state: PerceiveDoor}
      - {name: Stance, state: SwingStance}
      - {name: Drive, state: DriveAround}
      - {name: Grasp, state: GraspHandle}
      - {name: Swing, state: RotateWithDoor}
      - {name: Push, state: PullHandle}
      - {name: Release, state: ShapeGripper}
      - {name: Retract, state: MoveHandTo}
      - {name: Tuck, state: MoveJoints}
      - {name: Return, state: ReturnToLandmark}
      - {name: Verify, state: VerifyDoor}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
    initial:
      target: ChooseHand
      mappings: [{from: parent.input.hand, to: hand}, {from: parent.input.door, to: door}]
    transitions:
      - {source: ChooseHand, event: Chosen, target: Perceive, mappings: [{from: output.hand, to: parent.local.hand}, {from: parent.input.door, to: door}]}
      - {source: ChooseHand, event: failure, target: Failure}
      - {source: Perceive, event: Closed, target: Success, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Perceive, event: Open, target: Stance, mappings: [{from: parent.input.door, to: door}, {from: parent.input.arm_angle, to: arm_angle}]}
      - {source: Perceive, event: failure, target: Failure}
      - {source: Stance, event: Chosen, target: Drive, mappings: [{from: output.pose, to: pose}, {from: parent.input.location, to: location}]}
      - {source: Stance, event: failure, target: Failure}
      - {source: Drive, event: Arrived, target: Grasp, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.door, to: door}]}
      - {source: Drive, event: Blocked, target: Failure}
      - {source: Drive, event: failure, target: Failure}
      - {source: Grasp, event: Holding, target: Swing, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.door, to: door}, {from: parent.input.arm_angle, to: to_angle}]}
      - {source: Grasp, event: Empty, target: Release, mappings: &release [{from: parent.local.hand, to: hand}, {value: open, to: shape}]}
      - {source: Grasp, event: Missed, target: Release, mappings: *release}
      - {source: Grasp, event: failure, target: Failure}
      - {source: Swing, event: Swung, target: Push, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.door, to: door}, {from: parent.input.close_angle, to: to_angle}]}
      - {source: Swing, event: Slipped, target: Release, mappings: *release}
      - {source: Swing, event: Blocked, target: Release, mappings: *release}
      - {source: Swing, event: failure, target: Failure}
      - {source: Push, event: Pulled, target: Release, mappings: *release}
      - {source: Push, event: Slipped, target: Release, mappings: *release}
      - {source: Push, event: failure, target: Failure}
      - {source: Release, event: Opened, target: Retract, mappings: [{from: parent.local.hand, to: hand}, {value: true, to: relative}, {from: parent.input.retract, to: back}]}
      - {source: Release, event: failure, target: Failure}
      - {source: Retract, event: Reached, target: Tuck, mappings: &tuck [{from: parent.local.hand, to: hand}, {value: rest, to: posture}]}
      - {source: Retract, event: Missed, target: Tuck, mappings: *tuck}
      - {source: Retract, event: failure, target: Failure}
      - {source: Tuck, event: Moved, target: Return, mappings: &return [{from: parent.input.location, to: location}]}
      - {source: Tuck, event: Missed, target: Return, mappings: *return}
      - {source: Tuck, event: failure, target: Failure}
      - {source: Return, event: Arrived, target: Verify, mappings: &verify [{from: parent.input.door, to: door}, {value: closed, to: want}, {from: parent.input.close_angle, to: expect}]}
      - {source: Return, event: Blocked, target: Verify, mappings: *verify}
      - {source: Return, event: failure, target: Failure}
      - {source: Verify, event: Done, target: Success, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Verify, event: NotDone, target: Failure, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Verify, event: failure, target: Failure}
  - name: DriveAround
    behaviour: DriveAround
    requires: [robot]
    inputs:
      pose: list
      location: entity
      clearance: {type: float, optional: true}
      speed: {type: float, optional: true}
      timeout: {type: float, optional: true}
  - name: GraspHandle
    behaviour: GraspHandle
    requires: [robot]
    inputs:
      hand: str
      door: entity
      pregrasp: {type: float, optional: true}
      approach_speed: {type: float, optional: true}
      grasp_speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
      force: {type: float, optional: true}
      min_opening: {type: float, optional: true}
  - name: SwingStance
    behaviour: SwingStance
    requires: [robot]
    inputs:
      door: entity
      back: {type: float, optional: true}
      side: {type: float, optional: true}
      arm_angle: float
    outputs:
      pose: {type: list, optional: true}
