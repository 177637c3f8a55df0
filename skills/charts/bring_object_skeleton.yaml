# Fetch an object and put it down somewhere else: the skeleton of the BringObject skill.
chart: BringObjectSkeleton
root: BringObject
description: Move to the object, grasp it, move to the destination, place it.
include: [skill_skeletons.yaml]
profiles:
  - name: root
    defaults:
      MoveTo: {speed: 0.3}
  - name: armar
    parent: root
    defaults:
      MoveTo: {speed: 0.5, timeout: 60.0}
  - name: simulation
    parent: armar
    defaults:
      MoveTo: {timeout: 20.0}
states:
  - name: BringObject
    inputs:
      object: entity
      destination: entity
      object_pose: {type: pose, default: {position: [0.0, 0.0, 0.0], orientation: [1.0, 0.0, 0.0, 0.0]}}
    locals:
      grasp_pose: {type: pose, optional: true}
    outputs:
      placed_at: {type: vector3, optional: true}
    substates:
      - name: MoveToObject
        state: MoveTo
        timers: [{event: timeout, after: timeout}]
      - {name: Grasp, state: GraspObject}
      - {name: MoveToDestination, state: MoveTo}
      - {name: Place, state: PlaceObject}
      - {name: Succeeded, kind: end}
      - {name: Failed, kind: end}
    initial:
      target: MoveToObject
      mappings: [{from: parent.input.object, to: target}]
    transitions:
      - source: MoveToObject
        event: arrived
        target: Grasp
        mappings:
          - {from: parent.input.object, to: object}
          - {from: parent.input.object_pose, to: object_pose}
      - {source: MoveToObject, event: timeout, target: Failed}
      - {source: MoveToObject, event: failure, target: Failed}
      - source: Grasp
        event: Grasped
        target: MoveToDestination
        mappings:
          - {from: parent.input.destination, to: target}
          - {from: output.object_pose, to: parent.local.grasp_pose}
      - {source: Grasp, event: Failed, target: Failed}
      - {source: MoveToDestination, event: arrived, target: Place, mappings: [{from: parent.input.destination, to: location}, {from: parent.local.grasp_pose, to: position, via: position_of}]}
      - {source: MoveToDestination, event: failure, target: Failed}
      - source: Place
        event: placed
        target: Succeeded
        mappings: [{from: output.position, to: parent.output.placed_at}]
      - {source: Place, event: failure, target: Failed}
