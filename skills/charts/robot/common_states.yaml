# Small reusable leaf states the robot skills are built from. Behaviours: skills/states/.
# Tunable inputs are optional here; their values come from the robot's profile
# (sim_robot_profile.yaml) or from the skill that uses the state.
chart: CommonStates
root: StopRobot
description: Catalogue of reusable robot states (move joints, move hand, gripper, servo, stop, wait, localize).
states:
  - name: StopRobot
    description: Stop every motion now.
    behaviour: StopRobot
    requires: [robot]
  - name: MoveHandTo
    description: Hand's grasp frame to a point given relative to a target (or to the hand itself).
    behaviour: MoveHandTo
    requires: [robot]
    inputs:
      hand: str
      target: {type: vector3, optional: true}
      relative: {type: bool, default: false}
      back: {type: float, default: 0.0}
      up: {type: float, default: 0.0}
      keep_orientation: {type: bool, default: false}
      approach: {type: vector3, optional: true}
      hand_z: {type: vector3, optional: true}
      pitch: {type: float, optional: true}
      speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
    outputs:
      position: {type: vector3, optional: true}
  - name: MoveJoints
    description: One arm's joints to a posture and/or angles.
    behaviour: MoveJoints
    requires: [robot]
    inputs:
      hand: str
      posture: {type: str, default: none}
      joints: {type: dict, default: {}}
      offsets: {type: dict, default: {}}
      duration: {type: float, optional: true}
  - name: ShapeGripper
    description: Open a gripper, or close it with a force.
    behaviour: ShapeGripper
    requires: [robot]
    inputs:
      hand: str
      shape: str
      width: {type: float, optional: true, description: "open only to this finger gap (m)"}
      open_margin: {type: float, optional: true}
      force: {type: float, optional: true}
      touch_force: {type: float, optional: true}
      min_opening: {type: float, optional: true}
      tare: {type: bool, optional: true, description: "open only: the hand is empty, tare its wrist sensor"}
      tare_wait: {type: float, optional: true, description: "how long the arm settles before the tare (s)"}
    outputs:
      opening: {type: float, optional: true}
      closed_at: {type: pose, optional: true, description: "close only: the hand's pose when its fingers closed on something"}
  - name: VisualServo
    description: Look again at the object and move the hand onto the perceived grasp point.
    behaviour: VisualServo
    requires: [robot]
    inputs:
      hand: str
      object: entity
      target: vector3
      offset: {type: vector3, default: [0.0, 0.0, 0.0]}
      above: {type: float, default: 0.0}
      pitch: {type: float, optional: true}
      max_correction: {type: float, optional: true}
      shorten: {type: float, optional: true}
      shorten_step: {type: float, optional: true}
      line_tolerance: {type: float, optional: true, description: how far off its line the hand may pass while closing in (m)}
      look_time: {type: float, optional: true}
      steps: {type: int, optional: true}
      keep_orientation: {type: bool, default: false, description: keep the hand's orientation and close in along the line from where it is}
      continuous: {type: bool, default: true, description: keep the arm's configuration continuous (fingers around an object)}
      speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
    outputs:
      position: {type: vector3, optional: true}
  - name: WaitFor
    description: Let time pass until a named condition holds or a timeout.
    behaviour: WaitFor
    requires: [robot]
    inputs:
      condition: {type: str, default: elapsed}
      timeout: {type: float, optional: true}
      period: {type: float, optional: true}
      hand: {type: str, optional: true}
  - name: LocalizeObject
    description: Look where memory believes the object is and confirm it with the camera; a carrying hand in the view steps aside first.
    behaviour: LocalizeObject
    requires: [robot]
    inputs:
      object: entity
      looks: {type: int, optional: true}
      look_time: {type: float, optional: true}
      clear_margin: {type: float, optional: true, description: "a carried object's side clearance from the line of sight (m)"}
      clear_speed: {type: float, optional: true}
      clear_tolerance: {type: float, optional: true}
      occupied_radius: {type: float, optional: true, description: "another object seen this near the believed spot: the looked-for one is not there (m)"}
    outputs:
      position: {type: vector3, optional: true}
  - name: BackOffHand
    description: Step the base back along the way a hand's fingers point, the arm held still, so that open fingers slide off a handle.
    behaviour: BackOffHand
    requires: [robot]
    inputs:
      hand: str
      distance: {type: float, optional: true}
      speed: {type: float, optional: true}
      timeout: {type: float, optional: true}
  - name: RepositionBase
    description: Step the base so that a target lies in the hand's comfortable workspace.
    behaviour: RepositionBase
    requires: [robot]
    inputs:
      hand: str
      target: vector3
      forward: {type: float, optional: true}
      lateral: {type: float, optional: true}
      inside_lateral: {type: float, optional: true}
      location: {type: entity, optional: true}
      max_advance: {type: float, optional: true}
      reach_slack: {type: float, optional: true}
      base_half_length: {type: float, optional: true}
      base_half_width: {type: float, optional: true}
      furniture_gap: {type: float, optional: true}
      max_retreat: {type: float, optional: true}
      max_shift: {type: float, optional: true}
      deadband: {type: float, optional: true}
      speed: {type: float, optional: true}
      timeout: {type: float, optional: true}
    outputs:
      advance: {type: float, optional: true}
  - name: StowArms
    description: Tuck every arm whose gripper holds nothing (drawn out of the furniture first); draw a holding hand back near the base.
    behaviour: StowArms
    requires: [robot]
    inputs:
      duration: {type: float, optional: true}
      tolerance: {type: float, optional: true}
      hand_tolerance: {type: float, optional: true}
      clear: {type: float, optional: true}
      lift: {type: float, optional: true}
      speed: {type: float, optional: true}
      max_back: {type: float, optional: true}
      base_speed: {type: float, optional: true}
      base_timeout: {type: float, optional: true}
      carry_clear: {type: float, optional: true, description: a holding hand is drawn back to this far ahead of the base (m)}
  - name: Withdraw
    description: Draw a hand straight out of where it reached (the base backs off if the arm cannot), open it if empty, tuck it.
    behaviour: Withdraw
    requires: [robot]
    inputs:
      hand: str
      clear: {type: float, optional: true}
      lift: {type: float, optional: true}
      speed: {type: float, optional: true}
      tolerance: {type: float, optional: true}
      max_back: {type: float, optional: true}
      base_speed: {type: float, optional: true}
      base_timeout: {type: float, optional: true}
      duration: {type: float, optional: true}
  - name: CarryPose
    description: Bring a hand (with what it holds) to the carry pose in front of the base.
    behaviour: CarryPose
    requires: [robot]
    inputs:
      hand: str
      forward: {type: float, optional: true}
      lateral: {type: float, optional: true}
      height: {type: float, optional: true}
      pitch: {type: float, optional: true}
      approach: {type: vector3, optional: true}
      hand_z: {type: vector3, optional: true}
      speed: {type: float, optional: true}
      location: {type: str, optional: true}
      keep_orientation: {type: bool, optional: true}
      keep_height: {type: bool, optional: true}
      tolerance: {type: float, optional: true}
