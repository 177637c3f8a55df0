# CloseDoor (the fridge): perceive, stand by the open panel, sweep the hand along its
# outer side back to nearly closed, tuck, perceive the angle. Outcomes: Success, Failure.
chart: CloseDoor
description: Close a hinged door by pushing its panel.
include: [open_door.yaml]
states:
  - name: CloseDoor
    inputs:
      hand: str
      door: entity
      location: {type: entity, optional: true}
      close_angle: {type: float, optional: true, description: angle the panel is pushed back to (rad)}
      back: {type: float, optional: true}
      side: {type: float, optional: true}
    outputs:
      angle: {type: float, optional: true}
    substates:
      - {name: Perceive, state: PerceiveDoor}
      - {name: Stance, state: DoorStance}
      - {name: Drive, state: DriveTo}
      - {name: Push, state: PushPanel}
      - {name: Tuck, state: MoveJoints}
      - {name: Verify, state: VerifyDoor}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
    initial:
      target: Perceive
      mappings: [{from: parent.input.door, to: door}]
    transitions:
      - {source: Perceive, event: Closed, target: Success, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Perceive, event: Open, target: Stance, mappings: [{from: parent.input.door, to: door}, {from: parent.input.back, to: back}, {from: parent.input.side, to: side}]}
      - {source: Perceive, event: failure, target: Failure}
      - {source: Stance, event: Chosen, target: Drive, mappings: [{from: output.pose, to: pose}]}
      - {source: Stance, event: failure, target: Failure}
      - {source: Drive, event: Arrived, target: Push, mappings: [{from: parent.input.hand, to: hand}, {from: parent.input.door, to: door}, {from: parent.input.close_angle, to: to_angle}]}
      - {source: Drive, event: Blocked, target: Failure}
      - {source: Drive, event: failure, target: Failure}
      - {source: Push, event: Pushed, target: Tuck, mappings: &tuck [{from: parent.input.hand, to: hand}, {value: rest, to: posture}]}
      - {source: Push, event: Missed, target: Tuck, mappings: *tuck}
      - {source: Push, event: failure, target: Failure}
      - {source: Tuck, event: Moved, target: Verify, mappings: &verify [{from: parent.input.door, to: door}, {value: closed, to: want}]}
      - {source: Tuck, event: Missed, target: Verify, mappings: *verify}
      - {source: Tuck, event: failure, target: Failure}
      - {source: Verify, event: Done, target: Success, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Verify, event: NotDone, target: Failure, mappings: [{from: output.angle, to: parent.output.angle}]}
      - {source: Verify, event: failure, target: Failure}
