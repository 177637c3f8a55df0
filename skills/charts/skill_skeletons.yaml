# Skeletons of the robot skills the other charts use. They declare the interfaces
# (parameters, outcomes, observers); the skills issue adds their behaviours.
chart: SkillSkeletons
root: GraspObject
description: Approach an object with the hand until close enough, close the hand until contact.
observers:
  hand:
    pose: pose
    force: vector3
    closed: bool
states:
  - name: MoveTo
    description: Drive the base to a landmark; emits 'arrived' (from its behaviour).
    inputs:
      target: entity
      speed: {type: float, default: 0.3}
      timeout: {type: float, default: 30.0}
    outputs:
      pose: {type: pose, optional: true}
  - name: MoveHand
    description: Move the hand towards a pose.
    inputs:
      target: pose
      speed: {type: float, default: 0.1}
  - name: CloseHand
    inputs:
      effort: {type: float, default: 0.5}
  - name: PlaceObject
    inputs:
      location: entity
      position: {type: vector3, optional: true}
    outputs:
      position: {type: vector3, optional: true}
  - name: GraspObject
    inputs:
      object: entity
      object_pose: pose
      approach_timeout: {type: float, default: 10.0}
    outputs:
      object_pose: {type: pose, optional: true}
    substates:
      - name: Approach
        state: MoveHand
        conditions:
          - {event: reached, when: "distance(hand.pose, $target) < 0.02"}
      - name: Close
        state: CloseHand
        conditions:
          - {event: contact, when: "magnitude(hand.force) > 5.0 and hand.closed == true"}
        timers:
          - {event: timeout, after: 5.0}
      - {name: Grasped, kind: end}
      - {name: Failed, kind: end}
    initial:
      target: Approach
      mappings: [{from: parent.input.object_pose, to: target}]
    transitions:
      - {source: Approach, event: reached, target: Close}
      - {source: Approach, event: failure, target: Failed}
      - source: Close
        event: contact
        target: Grasped
        mappings: [{from: parent.input.object_pose, to: parent.output.object_pose}]
      - {source: Close, event: timeout, target: Failed}
