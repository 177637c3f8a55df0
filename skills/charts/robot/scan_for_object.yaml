# ScanForObject: autonomous gaze selection (skills/scan.py) in a loop: choose the view
# with the most uncertainty of the requested objects, look, perceive, repeat.
# Outcomes: Success (all found), ObjectNotFound.
chart: ScanForObject
description: Look for objects, choosing each view by pose uncertainty and localization priority.
include: [common_states.yaml]
states:
  - name: ScanForObject
    inputs:
      objects: list
    locals:
      found: {type: list, default: []}
      visited: {type: list, default: []}
    outputs:
      found: {type: list, optional: true}
    substates:
      - {name: Select, state: SelectView}
      - {name: Look, state: LookAndPerceive}
      - {name: Success, kind: end}
      - {name: ObjectNotFound, kind: end}
    initial:
      target: Select
      mappings:
        - {from: parent.input.objects, to: objects}
        - {from: parent.local.found, to: found}
        - {from: parent.local.visited, to: visited}
    transitions:
      - source: Select
        event: View
        target: Look
        mappings:
          - {from: output.point, to: point}
          - {from: output.visited, to: parent.local.visited}
          - {from: parent.local.found, to: found}
      - {source: Select, event: AllFound, target: Success, mappings: [{from: parent.local.found, to: parent.output.found}]}
      - {source: Select, event: Exhausted, target: ObjectNotFound, mappings: [{from: parent.local.found, to: parent.output.found}]}
      - {source: Select, event: failure, target: ObjectNotFound}
      - source: Look
        event: Looked
        target: Select
        mappings:
          - {from: output.found, to: parent.local.found}
          - {from: output.found, to: found}
          - {from: parent.input.objects, to: objects}
          - {from: parent.local.visited, to: visited}
      - {source: Look, event: failure, target: ObjectNotFound}
  - name: SelectView
    behaviour: SelectView
    requires: [robot]
    inputs:
      objects: list
      found: list
      visited: list
      other_weight: {type: float, optional: true}
      fov_share: {type: float, optional: true}
      max_views: {type: int, optional: true}
    outputs:
      point: {type: vector3, optional: true}
      visited: {type: list, optional: true}
  - name: LookAndPerceive
    behaviour: LookAndPerceive
    requires: [robot]
    inputs:
      point: vector3
      found: list
      look_time: {type: float, optional: true}
    outputs:
      found: {type: list, optional: true}
