# HandOver: hold the object out to a person, wait for their hand, let go, withdraw, verify.
# Outcomes: Success, Failure.
chart: HandOver
description: Hand the held object to a person's hand.
include: [common_states.yaml]
states:
  - name: HandOver
    inputs:
      hand: str
      object: entity
      receiver: entity
      offer_speed: {type: float, optional: true}
      max_advance: {type: float, optional: true}
      wait: {type: float, optional: true, description: time the person gets to put a hand under the object (s)}
      withdraw: {type: float, optional: true}
    locals:
      position: {type: vector3, optional: true}
      from_above: {type: bool, optional: true}
    substates:
      - {name: CheckHolding, state: WaitFor}
      - {name: Point, state: HandoverPoint}
      - {name: Reposition, state: RepositionBase}
      - {name: Offer, state: MoveHandTo}
      - {name: Wait, state: WaitFor}
      - {name: Release, state: ShapeGripper}
      - {name: Withdraw, state: MoveHandTo}
      - {name: Tuck, state: MoveJoints}
      - {name: Verify, state: VerifyHandover}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
    initial:
      target: CheckHolding
      mappings: [{from: parent.input.hand, to: hand}, {value: gripper_holding, to: condition}, {value: 0.0, to: timeout}]
    transitions:
      - {source: CheckHolding, event: Holds, target: Point, mappings: [{from: parent.input.receiver, to: receiver}, {from: parent.input.hand, to: hand}, {from: parent.input.object, to: object}]}
      - {source: CheckHolding, event: Timeout, target: Failure}
      - {source: CheckHolding, event: failure, target: Failure}
      - source: Point
        event: Chosen
        target: Reposition
        mappings:
          - {from: output.position, to: parent.local.position}
          - {from: output.from_above, to: parent.local.from_above}
          - {from: output.position, to: target}
          - {from: parent.input.hand, to: hand}
          - {from: parent.input.max_advance, to: max_advance}
      - {source: Point, event: NoReceiver, target: Failure}
      - {source: Point, event: failure, target: Failure}
      - source: Reposition
        event: Done
        target: Offer
        mappings:
          - {from: parent.input.hand, to: hand}
          - {from: parent.local.position, to: target}
          - {from: parent.local.from_above, to: keep_orientation}
          - {from: parent.input.offer_speed, to: speed}
      - {source: Reposition, event: OutOfReach, target: Failure}
      - {source: Reposition, event: Blocked, target: Failure}
      - {source: Reposition, event: failure, target: Failure}
      - {source: Offer, event: Reached, target: Wait, mappings: [{from: parent.input.wait, to: timeout}]}
      - {source: Offer, event: Missed, target: Failure}
      - {source: Offer, event: failure, target: Failure}
      - {source: Wait, event: Elapsed, target: Release, mappings: [{from: parent.input.hand, to: hand}, {value: open, to: shape}]}
      - {source: Wait, event: failure, target: Failure}
      - source: Release
        event: Opened
        target: Withdraw
        mappings: [{from: parent.input.hand, to: hand}, {value: true, to: relative}, {from: parent.input.withdraw, to: back}]
      - {source: Release, event: failure, target: Failure}
      - {source: Withdraw, event: Reached, target: Tuck, mappings: [{from: parent.input.hand, to: hand}, {value: rest, to: posture}]}
      - {source: Withdraw, event: Missed, target: Tuck, mappings: [{from: parent.input.hand, to: hand}, {value: rest, to: posture}]}
      - {source: Withdraw, event: failure, target: Failure}
      - source: Tuck
        event: Moved
        target: Verify
        mappings: &verify
          - {from: parent.input.hand, to: hand}
          - {from: parent.input.object, to: object}
          - {from: parent.input.receiver, to: receiver}
          - {from: parent.local.position, to: position}
      - {source: Tuck, event: Missed, target: Verify, mappings: *verify}
      - {source: Tuck, event: failure, target: Failure}
      - {source: Verify, event: Taken, target: Success}
      - {source: Verify, event: NotTaken, target: Failure}
      - {source: Verify, event: failure, target: Failure}
  - name: HandoverPoint
    behaviour: HandoverPoint
    requires: [robot]
    inputs:
      receiver: entity
      reach: {type: float, optional: true}
      side: {type: float, optional: true}
      height: {type: float, optional: true}
      hand: {type: str, optional: true}
      object: {type: entity, optional: true}
      clearance: {type: float, optional: true, description: "how far the held object's bottom stays above the surface under the offer point (m)"}
    outputs:
      position: {type: vector3, optional: true}
      from_above: {type: bool, optional: true}
  - name: VerifyHandover
    behaviour: VerifyHandover
    requires: [robot]
    inputs:
      hand: str
      object: entity
      receiver: entity
      position: vector3
      lost_sigma: {type: float, optional: true}
      look_time: {type: float, optional: true}
      radius: {type: float, optional: true}
      min_height: {type: float, optional: true}
      stand_margin: {type: float, optional: true, description: "an object seen no higher than this above its standing height stands on the surface (m)"}
