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
      pregrasp: {type: float, optional: true, description: pre-grasp distance short of the handle (m)}
      far_pregrasp: {type: float, optional: true, description: "a farther pre-grasp first (m): the straight path from the tucked arm may not be free"}
      approach_speed: {type: float, optional: true}
      grasp_speed: {type: float, optional: true}
      handle_tolerance: {type: float, optional: true, description: how near the handle the hand must end (m)}
      grip_force: {type: float, optional: true, description: squeezing force on the handle (N)}
      tuck: {type: float, optional: true, description: time the free arm takes back to its rest posture (s)}
    locals:
      hand: {type: str, optional: true}
      handle: {type: vector3, optional: true}
      approach: {type: vector3, optional: true}
    outputs:
      angle: {type: float, optional: true}
    substates:
      - {name: ChooseHand, state: DoorHand}
      - {name: Perceive, state: PerceiveDoor}
      - {name: Stance, state: SwingStance}
      - {name: Drive, state: DriveAround}
      - {name: Stop, state: StopRobot}
      - {name: Look, state: LocateHandle}
      - {name: OpenHand, state: ShapeGripper}
      - {name: FarPreGrasp, state: MoveHandTo}
      - {name: PreGrasp, state: MoveHandTo}
      - {name: Approach, state: MoveHandTo}
      - {name: Grip, state: ShapeGripper}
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
      - {source: Drive, event: Arrived, target: Look, mappings: [{from: parent.input.door, to: door}]}
      # a base that did not arrive (blocked, or out of time while still driving) stands still
      - {source: Drive, event: Blocked, target: Stop}
      - {source: Stop, event: Stopped, target: Failure}
      - {source: Stop, event: failure, target: Failure}
      - {source: Drive, event: failure, target: Failure}
      # the handle is grasped into its outer face, whatever the door's angle (LocateHandle's approach)
      - {source: Look, event: Located, target: OpenHand, mappings: [{from: output.handle, to: parent.local.handle}, {from: output.approach, to: parent.local.approach}, {from: parent.local.hand, to: hand}, {value: open, to: shape}]}
      - {source: Look, event: failure, target: Failure}
      - source: OpenHand
        event: Opened
        target: FarPreGrasp
        mappings: &to_handle
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.handle, to: target}
          - {from: parent.local.approach, to: approach}
          - {value: [0.0, 0.0, 1.0], to: hand_z}
          - {from: parent.input.far_pregrasp, to: back}
          - {from: parent.input.approach_speed, to: speed}
          - {from: parent.input.handle_tolerance, to: tolerance}
      - {source: OpenHand, event: failure, target: Failure}
      - source: FarPreGrasp
        event: Reached
        target: PreGrasp
        mappings: &pregrasp
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.handle, to: target}
          - {from: parent.local.approach, to: approach}
          - {value: [0.0, 0.0, 1.0], to: hand_z}
          - {from: parent.input.pregrasp, to: back}
          - {from: parent.input.approach_speed, to: speed}
          - {from: parent.input.handle_tolerance, to: tolerance}
      # the farther pose is a detour only: the nearer one may still be reachable
      - {source: FarPreGrasp, event: Missed, target: PreGrasp, mappings: *pregrasp}
      - {source: FarPreGrasp, event: failure, target: Failure}
      - source: PreGrasp
        event: Reached
        target: Approach
        mappings:
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.handle, to: target}
          - {from: parent.local.approach, to: approach}
          - {value: [0.0, 0.0, 1.0], to: hand_z}
          - {from: parent.input.grasp_speed, to: speed}
          - {from: parent.input.handle_tolerance, to: tolerance}
      - {source: PreGrasp, event: Missed, target: Release, mappings: &release [{from: parent.local.hand, to: hand}, {value: open, to: shape}]}
      - {source: PreGrasp, event: failure, target: Failure}
      # ending a little off the handle is no failure yet: the closing fingers tell (Grip)
      - {source: Approach, event: Reached, target: Grip, mappings: &grip [{from: parent.local.hand, to: hand}, {value: close, to: shape}, {from: parent.input.grip_force, to: force}, {value: 0.0, to: touch_force}]}
      - {source: Approach, event: Missed, target: Grip, mappings: *grip}
      - {source: Approach, event: failure, target: Failure}
      - {source: Grip, event: Holding, target: Swing, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.door, to: door}, {from: parent.input.arm_angle, to: to_angle}]}
      - {source: Grip, event: Empty, target: Release, mappings: *release}
      - {source: Grip, event: failure, target: Failure}
      - {source: Swing, event: Swung, target: Push, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.door, to: door}, {from: parent.input.close_angle, to: to_angle}]}
      - {source: Swing, event: Slipped, target: Release, mappings: *release}
      - {source: Swing, event: Blocked, target: Release, mappings: *release}
      - {source: Swing, event: failure, target: Failure}
      - {source: Push, event: Pulled, target: Release, mappings: *release}
      - {source: Push, event: Slipped, target: Release, mappings: *release}
      - {source: Push, event: failure, target: Failure}
      - {source: Release, event: Opened, target: Retract, mappings: [{from: parent.local.hand, to: hand}, {value: true, to: relative}, {from: parent.input.retract, to: back}]}
      - {source: Release, event: failure, target: Failure}
      - {source: Retract, event: Reached, target: Tuck, mappings: &tuck [{from: parent.local.hand, to: hand}, {value: rest, to: posture}, {from: parent.input.tuck, to: duration}]}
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
