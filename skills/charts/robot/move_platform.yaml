# MovePlatformToLandmark: stow the arms, plan over the navigation graph, drive from
# waypoint to waypoint, check the final pose. Outcomes: Success, Failure.
chart: MovePlatformToLandmark
description: Drive the base to a landmark along the navigation graph.
include: [common_states.yaml]
states:
  - name: MovePlatformToLandmark
    inputs:
      target: entity
      speed: {type: float, optional: true}
      timeout: {type: float, optional: true, description: time budget for the whole path (s)}
    locals:
      waypoints: {type: list, optional: true}
    outputs:
      error: {type: float, optional: true}
      reason: {type: str, optional: true}
    substates:
      - {name: Stow, state: StowArms}
      - {name: Plan, state: PlanPath}
      - {name: Drive, state: FollowPath}
      - {name: Check, state: CheckArrival}
      - {name: Stop, state: StopRobot}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
    initial: Stow
    transitions:
      - {source: Stow, event: Stowed, target: Plan, mappings: [{from: parent.input.target, to: target}]}
      - {source: Stow, event: Missed, target: Failure, mappings: [{value: arms could not be stowed, to: parent.output.reason}]}
      - {source: Stow, event: failure, target: Failure}
      - source: Plan
        event: Planned
        target: Drive
        mappings:
          - {from: output.waypoints, to: waypoints}
          - {from: parent.input.speed, to: speed}
          - {from: parent.input.timeout, to: timeout}
      - {source: Plan, event: NoPath, target: Failure, mappings: [{value: no path, to: parent.output.reason}]}
      - {source: Plan, event: failure, target: Failure}
      - {source: Drive, event: Arrived, target: Check, mappings: [{from: parent.input.target, to: target}]}
      - {source: Drive, event: Blocked, target: Stop, mappings: [{value: path blocked, to: parent.output.reason}]}
      - {source: Drive, event: Timeout, target: Stop, mappings: [{value: timeout, to: parent.output.reason}]}
      - {source: Drive, event: failure, target: Stop}
      - {source: Stop, event: Stopped, target: Failure}
      - {source: Stop, event: failure, target: Failure}
      - {source: Check, event: Arrived, target: Success, mappings: [{from: output.error, to: parent.output.error}]}
      - {source: Check, event: OffTarget, target: Failure, mappings: [{from: output.error, to: parent.output.error}, {value: ended off the landmark, to: parent.output.reason}]}
      - {source: Check, event: failure, target: Failure}
  - name: PlanPath
    behaviour: PlanPath
    requires: [robot]
    inputs:
      target: entity
      at_start: {type: float, optional: true, description: closer than this to the start landmark counts as standing there (m)}
    outputs:
      waypoints: {type: list, optional: true}
  - name: FollowPath
    behaviour: FollowPath
    requires: [robot]
    inputs:
      waypoints: list
      speed: {type: float, optional: true}
      segment_timeout: {type: float, optional: true}
      timeout: {type: float, optional: true}
  - name: CheckArrival
    behaviour: CheckArrival
    requires: [robot]
    inputs:
      target: entity
      position_tolerance: {type: float, optional: true}
      yaw_tolerance: {type: float, optional: true}
      settle: {type: float, optional: true}
      relocalize: {type: float, optional: true, description: longest wait for scans to fix an uncertain pose (s)}
    outputs:
      error: {type: float, optional: true}
