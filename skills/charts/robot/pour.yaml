# Pour: find the target container, bring the held source over it, roll the wrist so the
# contents fall out (particles, by physics), roll back, look into the target.
# Outcomes: Success, Failure, ObjectNotFound.
chart: Pour
description: Pour the contents of the held container into another container.
include: [common_states.yaml]
states:
  - name: Pour
    inputs:
      hand: str
      source: entity
      target: entity
      ingredient: {type: entity, optional: true}
      carry_speed: {type: float, optional: true}
      hold: {type: float, optional: true, description: time the container stays tilted (s)}
      tilt_duration: {type: float, optional: true}
      min_share: {type: float, optional: true}
      raise: {type: float, optional: true, description: how far the emptied source rises out of the target (m)}
    locals:
      position: {type: vector3, optional: true}
      over: {type: vector3, optional: true}
      offset: {type: vector3, optional: true}
      tilt: {type: dict, optional: true}
      untilt: {type: dict, optional: true}
      lift: {type: float, optional: true}
      before: {type: int, optional: true}
      load: {type: float, optional: true}
      seen: {type: int, optional: true}
      view: {type: float, optional: true}
      spilled: {type: int, optional: true}
    outputs:
      share: {type: float, optional: true}
    substates:
      - {name: CheckHolding, state: WaitFor}
      - {name: Measure, state: MeasureContents}
      - {name: Localize, state: LocalizeObject}
      - {name: Point, state: PourPoint}
      - {name: Reposition, state: RepositionBase}
      - {name: Lift, state: MoveHandTo}
      - {name: Over, state: MoveHandTo}
      - {name: Lower, state: VisualServo}
      - {name: Tilt, state: MoveJoints}
      - {name: Hold, state: WaitFor}
      - {name: Untilt, state: MoveJoints}
      - {name: Raise, state: MoveHandTo}
      - {name: Verify, state: VerifyPour}
      - {name: Success, kind: end}
      - {name: Failure, kind: end}
      - {name: ObjectNotFound, kind: end}
    initial:
      target: CheckHolding
      mappings: [{from: parent.input.hand, to: hand}, {value: gripper_holding, to: condition}, {value: 0.0, to: timeout}]
    transitions:
      # weigh the held source (a camera cannot look into a held can) and look into the target
      - {source: CheckHolding, event: Holds, target: Measure, mappings: [{from: parent.input.hand, to: hand}, {from: parent.input.source, to: source}, {from: parent.input.target, to: target}]}
      - {source: CheckHolding, event: Timeout, target: Failure}
      - {source: CheckHolding, event: failure, target: Failure}
      - source: Measure
        event: Measured
        target: Localize
        mappings:
          - {from: output.count, to: parent.local.before}
          - {from: output.load, to: parent.local.load}
          - {from: output.seen, to: parent.local.seen}
          - {from: output.view, to: parent.local.view}
          - {from: output.spilled, to: parent.local.spilled}
          - {from: parent.input.target, to: object}
      - {source: Measure, event: NotWeighed, target: Failure}
      - {source: Measure, event: failure, target: Failure}
      - {source: Localize, event: Found, target: Point, mappings: [{from: parent.input.hand, to: hand}, {from: output.position, to: target}, {from: parent.input.source, to: source}, {from: parent.input.target, to: container}]}
      - {source: Localize, event: NotFound, target: ObjectNotFound}
      - {source: Localize, event: failure, target: Failure}
      - source: Point
        event: Chosen
        target: Reposition
        mappings:
          - {from: output.position, to: parent.local.position}
          - {from: output.over, to: parent.local.over}
          - {from: output.offset, to: parent.local.offset}
          - {from: output.tilt, to: parent.local.tilt}
          - {from: output.untilt, to: parent.local.untilt}
          - {from: output.lift, to: parent.local.lift}
          - {from: output.position, to: target}
          - {from: parent.input.hand, to: hand}
      - {source: Point, event: Tipped, target: Failure}
      - {source: Point, event: failure, target: Failure}
      # up to the pour height first, then across: the source passes over the target's rim
      - source: Reposition
        event: Done
        target: Lift
        mappings:
          - {from: parent.input.hand, to: hand}
          - {value: true, to: relative}
          - {value: true, to: keep_orientation}
          - {from: parent.local.lift, to: up}
          - {from: parent.input.carry_speed, to: speed}
      # across at the height where the source clears the rim, then down beside it: a bottle
      # lowered beside the bowl on the way in crossed the rim and was knocked out of the hand
      - {source: Lift, event: Reached, target: Over, mappings: &over [{from: parent.input.hand, to: hand}, {from: parent.local.over, to: target}, {from: parent.input.carry_speed, to: speed}]}
      - {source: Lift, event: Missed, target: Over, mappings: *over}
      - {source: Lift, event: failure, target: Failure}
      - {source: Reposition, event: OutOfReach, target: Failure}
      - {source: Reposition, event: Blocked, target: Failure}
      - {source: Reposition, event: failure, target: Failure}
      # down beside the target where the camera sees it now: the arm crossing over may have
      # pushed it (the oil bottle pushed the bowl 5 cm, was lowered onto its rim where it had
      # stood and pushed it off the sideboard); pushed farther than the servo corrects, the
      # pour stops before the source is tilted
      - source: Over
        event: Reached
        target: Lower
        mappings:
          - {from: parent.input.hand, to: hand}
          - {from: parent.input.target, to: object}
          - {from: parent.local.position, to: target}
          - {from: parent.local.offset, to: offset}
          - {from: parent.input.carry_speed, to: speed}
          - {value: true, to: keep_orientation}
          - {value: false, to: continuous}
      - source: Lower
        event: Reached
        target: Tilt
        mappings: [{from: parent.input.hand, to: hand}, {from: parent.local.tilt, to: offsets}, {from: parent.input.tilt_duration, to: duration}]
      # a source stopped short of the pour height (its bottom on the table) pours from there;
      # Verify judges what arrived
      - {source: Lower, event: Missed, target: Tilt, mappings: [{from: parent.input.hand, to: hand}, {from: parent.local.tilt, to: offsets}, {from: parent.input.tilt_duration, to: duration}]}
      - {source: Lower, event: Lost, target: Failure}
      - {source: Lower, event: failure, target: Failure}
      - {source: Over, event: Missed, target: Failure}
      - {source: Over, event: failure, target: Failure}
      - {source: Tilt, event: Moved, target: Hold, mappings: [{from: parent.input.hold, to: timeout}]}
      - {source: Tilt, event: Missed, target: Hold, mappings: [{from: parent.input.hold, to: timeout}]}
      - {source: Tilt, event: failure, target: Failure}
      - source: Hold
        event: Elapsed
        target: Untilt
        mappings: [{from: parent.input.hand, to: hand}, {from: parent.local.untilt, to: offsets}, {from: parent.input.tilt_duration, to: duration}]
      - {source: Hold, event: failure, target: Failure}
      # up out of the target before anything else moves: the next skill's first step (a place's
      # base step) dragged a bottle left low beside the bowl through the bowl, 20 cm back
      - source: Untilt
        event: Moved
        target: Raise
        mappings: &raise
          - {from: parent.input.hand, to: hand}
          - {value: true, to: relative}
          - {value: true, to: keep_orientation}
          - {from: parent.input.raise, to: up}
          - {from: parent.input.carry_speed, to: speed}
      - {source: Untilt, event: Missed, target: Raise, mappings: *raise}
      - {source: Untilt, event: failure, target: Failure}
      - source: Raise
        event: Reached
        target: Verify
        mappings: &verify
          - {from: parent.input.hand, to: hand}
          - {from: parent.local.load, to: load}
          - {from: parent.local.seen, to: seen}
          - {from: parent.local.view, to: view}
          - {from: parent.local.spilled, to: spilled}
          - {from: parent.input.source, to: source}
          - {from: parent.input.target, to: target}
          - {from: parent.input.ingredient, to: ingredient}
          - {from: parent.local.before, to: before}
          - {from: parent.input.min_share, to: min_share}
      - {source: Raise, event: Missed, target: Verify, mappings: *verify}
      - {source: Raise, event: failure, target: Failure}
      - {source: Verify, event: Poured, target: Success, mappings: [{from: output.share, to: parent.output.share}]}
      - {source: Verify, event: NotPoured, target: Failure, mappings: [{from: output.share, to: parent.output.share}]}
      - {source: Verify, event: failure, target: Failure}
  - name: MeasureContents
    behaviour: MeasureContents
    requires: [robot]
    inputs:
      hand: str
      source: entity
      target: {type: entity, optional: true}
      weigh: {type: float, optional: true, description: how long the held source is weighed (s)}
    outputs:
      count: {type: int, optional: true}
      load: {type: float, optional: true}
      seen: {type: int, optional: true}
      view: {type: float, optional: true}
      spilled: {type: int, optional: true}
  - name: PourPoint
    behaviour: PourPoint
    requires: [robot]
    inputs:
      hand: str
      target: vector3
      height: {type: float, optional: true}
      lead: {type: float, optional: true, description: "the mouth comes to rest this far short of the target's centre (m)"}
      angle: {type: float, optional: true}
      roll_joint: {type: str, optional: true}
      source: {type: entity, optional: true}
      container: {type: entity, optional: true}
      clear: {type: float, optional: true, description: "source's bottom over the target's rim, or its base when beside it (m)"}
      gap: {type: float, optional: true, description: "the source's body off the target's rim (m)"}
      max_target_tilt: {type: float, optional: true, description: "a container turned farther from standing is not poured into (rad)"}
    outputs:
      position: {type: vector3, optional: true}
      offset: {type: vector3, optional: true, description: "from the target's centre to position (m)"}
      over: {type: vector3, optional: true}
      tilt: {type: dict, optional: true}
      untilt: {type: dict, optional: true}
      lift: {type: float, optional: true}
  - name: VerifyPour
    behaviour: VerifyPour
    requires: [robot]
    inputs:
      hand: str
      source: entity
      target: entity
      ingredient: {type: entity, optional: true}
      before: int
      load: float
      seen: {type: int, optional: true}
      view: {type: float, optional: true}
      spilled: {type: int, optional: true}
      min_view: {type: float, optional: true, description: share of the target's inside a look must reach}
      weigh: {type: float, optional: true}
      min_share: {type: float, optional: true}
      min_contained: {type: int, optional: true, description: the fewest particles that make the target contain the ingredient}
      weight_confidence: {type: float, optional: true, description: "how sure a judgement by weight alone is, in (0, 1]"}
    outputs:
      share: {type: float, optional: true}
      poured: {type: int, optional: true}
      inside: {type: int, optional: true}
      by: {type: str, optional: true}
