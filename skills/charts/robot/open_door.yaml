# OpenDoor (the fridge): perceive, stand facing the door, grasp the handle, pull it open
# with the arm to a first angle, then swing the whole base about the hinge to the full
# angle, let go, back the base off the handle along the fingers, tuck, drive back to the
# landmark around the door, perceive the angle.
# Outcomes: Success, Failure.
chart: OpenDoor
description: Open a hinged door by pulling its handle and pushing the panel.
include: [common_states.yaml]
states:
  - name: OpenDoor
    inputs:
      hand: str
      door: entity
      location: {type: entity, default: fridge}
      pregrasp: {type: float, optional: true}
      approach_speed: {type: float, optional: true}
      grasp_speed: {type: float, optional: true}
      grasp_back: {type: float, optional: true, description: "the grasp point stops this far short of the handle bar's centre (m)"}
      pull_angle: {type: float, optional: true, description: angle the handle is pulled to (rad)}
      open_angle: {type: float, optional: true, description: angle the panel is pushed to (rad)}
      retract: {type: float, optional: true, description: how far the base backs the open fingers off the handle (m)}
      done_angle: {type: float, optional: true, description: the door counts as opened beyond this angle (rad)}
      tuck: {type: float, optional: true, description: time the free arm takes back to its rest posture (s)}
    locals:
      handle: {type: vector3, optional: true}
      hand: {type: str, optional: true}
    outputs:
      angle: {type: float, optional: true}
    substates:
      - {name: ChooseHand, state: DoorHand}
      - {name: Perceive, state: PerceiveDoor}
      - {name: Stance, state: DoorStance}
      - {name: Drive, state: DriveTo}
      - {name: Stop, state: StopRobot}
      - {name: Look, state: LocateHandle}
      - {name: OpenHand, state: ShapeGripper}
      - {name: PreGrasp, state: MoveHandTo}
      - {name: Approach, state: MoveHandTo}
      - {name: Grip, state: ShapeGripper}
      - {name: Pull, state: PullHandle}
      - {name: Release, state: ShapeGripper}
      - {name: Retract, state: BackOffHand}
      - {name: Swing, state: RotateWithDoor}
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
      - {source: Perceive, event: Open, target: Success, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Perceive, event: Closed, target: Stance, mappings: [{from: parent.input.door, to: door}]}
      - {source: Perceive, event: failure, target: Failure}
      - {source: Stance, event: Chosen, target: Drive, mappings: [{from: output.pose, to: pose}]}
      - {source: Stance, event: failure, target: Failure}
      - {source: Drive, event: Arrived, target: Look, mappings: [{from: parent.input.door, to: door}]}
      # a base that did not arrive (blocked, or out of time while still driving) stands still
      - {source: Drive, event: Blocked, target: Stop}
      - {source: Stop, event: Stopped, target: Failure}
      - {source: Stop, event: failure, target: Failure}
      - {source: Drive, event: failure, target: Failure}
      - {source: Look, event: Located, target: OpenHand, mappings: [{from: output.handle, to: parent.local.handle}, {from: parent.local.hand, to: hand}, {value: open, to: shape}]}
      - {source: Look, event: failure, target: Failure}
      - source: OpenHand
        event: Opened
        target: PreGrasp
        mappings:
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.handle, to: target}
          - {from: parent.input.pregrasp, to: back}
          - {value: 0.0, to: pitch}
          - {from: parent.input.approach_speed, to: speed}
      - {source: OpenHand, event: failure, target: Failure}
      - source: PreGrasp
        event: Reached
        target: Approach
        mappings:
          - {from: parent.local.hand, to: hand}
          - {from: parent.local.handle, to: target}
          - {value: 0.0, to: pitch}
          - {from: parent.input.grasp_speed, to: speed}
          - {from: parent.input.grasp_back, to: back}
      - {source: PreGrasp, event: Missed, target: Tuck, mappings: &tuck [{from: parent.local.hand, to: hand}, {value: rest, to: posture}, {from: parent.input.tuck, to: duration}]}
      - {source: PreGrasp, event: failure, target: Failure}
      - {source: Approach, event: Reached, target: Grip, mappings: [{from: parent.local.hand, to: hand}, {value: close, to: shape}]}
      - {source: Approach, event: Missed, target: Grip, mappings: [{from: parent.local.hand, to: hand}, {value: close, to: shape}]}
      - {source: Approach, event: failure, target: Failure}
      - {source: Grip, event: Holding, target: Pull, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.door, to: door}, {from: parent.input.pull_angle, to: to_angle}]}
      - {source: Grip, event: Empty, target: Release, mappings: &release [{from: parent.local.hand, to: hand}, {value: open, to: shape}]}
      - {source: Grip, event: failure, target: Failure}
      - {source: Pull, event: Pulled, target: Swing, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.door, to: door}, {from: parent.input.open_angle, to: to_angle}]}
      - {source: Swing, event: Swung, target: Release, mappings: *release}
      - {source: Swing, event: Slipped, target: Release, mappings: *release}
      - {source: Swing, event: Blocked, target: Release, mappings: *release}
      - {source: Swing, event: failure, target: Failure}
      - {source: Pull, event: Slipped, target: Release, mappings: *release}
      - {source: Pull, event: failure, target: Failure}
      - {source: Release, event: Opened, target: Retract, mappings: [{from: parent.local.hand, to: hand}, {from: parent.input.retract, to: distance}]}
      - {source: Release, event: failure, target: Failure}
      - {source: Retract, event: Backed, target: Tuck, mappings: *tuck}
      - {source: Retract, event: Blocked, target: Tuck, mappings: *tuck}
      - {source: Retract, event: failure, target: Failure}
      - {source: Tuck, event: Moved, target: Return, mappings: &return [{from: parent.input.location, to: location}]}
      - {source: Tuck, event: Missed, target: Return, mappings: *return}
      - {source: Tuck, event: failure, target: Failure}
      - {source: Return, event: Arrived, target: Verify, mappings: &verify [{from: parent.input.door, to: door}, {value: open, to: want}, {from: parent.input.done_angle, to: open_angle}, {from: parent.input.open_angle, to: expect}]}
      - {source: Return, event: Blocked, target: Verify, mappings: *verify}
      - {source: Return, event: failure, target: Failure}
      - {source: Verify, event: Done, target: Success, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Verify, event: NotDone, target: Failure, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Verify, event: failure, target: Failure}
  - name: DoorHand
    description: The hand on the door's hinge side if it is free, else the hand the plan named.
    behaviour: DoorHand
    requires: [robot]
    inputs:
      hand: str
      door: entity
    outputs:
      hand: {type: str, optional: true}
  - name: PerceiveDoor
    behaviour: PerceiveDoor
    requires: [robot]
    inputs:
      door: entity
      open_angle: {type: float, optional: true}
    outputs:
      angle: {type: float, optional: true}
  - name: DoorStance
    behaviour: DoorStance
    requires: [robot]
    inputs:
      door: entity
      back: {type: float, optional: true}
      side: {type: float, optional: true}
    outputs:
      pose: {type: list, optional: true}
  - name: DriveTo
    behaviour: DriveTo
    requires: [robot]
    inputs:
      pose: list
      speed: {type: float, optional: true}
      timeout: {type: float, optional: true}
  - name: LocateHandle
    behaviour: LocateHandle
    requires: [robot]
    inputs:
      door: entity
      look_time: {type: float, optional: true}
    outputs:
      handle: {type: vector3, optional: true}
      approach: {type: vector3, optional: true}
  - name: PullHandle
    behaviour: PullHandle
    requires: [robot]
    inputs:
      hand: str
      door: entity
      to_angle: float
      step: {type: float, optional: true}
      speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
      settle: {type: float, optional: true}
      min_opening: {type: float, optional: true}
  - name: RotateWithDoor
    behaviour: RotateWithDoor
    requires: [robot]
    inputs:
      hand: str
      door: entity
      to_angle: float
      step: {type: float, optional: true}
      speed: {type: float, optional: true}
      timeout: {type: float, optional: true}
      min_opening: {type: float, optional: true}
  - name: ReturnToLandmark
    behaviour: ReturnToLandmark
    requires: [robot]
    inputs:
      location: entity
      clearance: {type: float, optional: true}
      speed: {type: float, optional: true}
      timeout: {type: float, optional: true}
  - name: PushPanel
    behaviour: PushPanel
    requires: [robot]
    inputs:
      hand: str
      door: entity
      to_angle: float
      radius: {type: float, optional: true}
      offset: {type: float, optional: true}
      beyond: {type: float, optional: true}
      height: {type: float, optional: true}
      step: {type: float, optional: true}
      speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
      settle: {type: float, optional: true}
  - name: VerifyDoor
    behaviour: VerifyDoor
    requires: [robot]
    inputs:
      door: entity
      want: str
      expect: {type: float, default: 0.0}
      open_angle: {type: float, optional: true}
      look_time: {type: float, optional: true}
    outputs:
      angle: {type: float, optional: true}
