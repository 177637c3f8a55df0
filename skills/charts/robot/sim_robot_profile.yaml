# Parameter defaults of the robot skills, per state template (dissertation §5: profiles
# root -> robot -> simulation/real). Every tunable number of the skills lives here; state
# code reads them as inputs. Units: metres, seconds, radians, newtons.
profiles:
  - name: root
    defaults:
      MoveJoints: {duration: 2.0}
      WaitFor: {timeout: 1.0, period: 0.05}
      # a hand more than `clear` ahead of the base centre is drawn out before it tucks
      # backing the base away by up to max_back at base_speed gives up after base_timeout
      StowArms: {duration: 2.0, tolerance: 0.05, hand_tolerance: 0.03, clear: 0.3, lift: 0.02, speed: 0.2,
                 max_back: 0.5, base_speed: 0.3, base_timeout: 7.0, carry_clear: 0.45}
      Withdraw: {clear: 0.3, lift: 0.02, speed: 0.2, tolerance: 0.03, max_back: 0.5, base_speed: 0.3,
                 base_timeout: 7.0, duration: 2.0}
      LocalizeObject: {looks: 2, look_time: 0.5, clear_margin: 0.12, clear_speed: 0.2, clear_tolerance: 0.03}
      LookAndPerceive: {look_time: 0.5}
      SelectView: {other_weight: 0.3, fov_share: 0.8, max_views: 6}
      # a base that stepped off its landmark (to reach into the fridge) first drives back onto it:
      # leaving diagonally swept a carried bottle into the fridge's side wall
      PlanPath: {at_start: 0.05}
      CheckArrival: {position_tolerance: 0.05, yaw_tolerance: 0.087, settle: 0.2, relocalize: 2.0}
      VerifyGrasp: {settle: 0.2}
      SelectArm: {min_grasp_height: 0.0,  # > 0 lifts the grasp of low objects (worse for the sponge)
                  min_top_width: 0.15,  # wider classes (the 24 cm bowl) by their grasp from above
                  max_side_height: 0.05,  # and lower ones (the 4 cm sponge): the side grasp's 6 cm pads hit the support
                  top_clearance: 0.04,  # pads reach 3.5 cm below the grasp point
                  lying_tilt: 0.8,  # tipped more than 46 degrees: lying on its side, grasped from above
                  # a lying object's grasp point steps 2.5 cm along its length (the fingers 3 cm
                  # from its ends) to the spot whose fingers, 1 cm outside the gap, clear neighbours most
                  lying_step: 0.025, lying_end_keep: 0.03, finger_margin: 0.01,
                  opening_margin: 0.02,  # gap over the narrow side where the class gives no side opening
                  default_pregrasp: 0.1}  # where the class defines no grasp
      VerifyPlacement: {look_time: 0.5, tolerance: 0.02, height_tolerance: 0.04, lost_sigma: 0.3, max_tilt: 0.3}
  - name: sim_robot
    parent: root
    defaults:
      # side grasp pitched down 0.25 rad so that the wrist rides above the grasp point
      MoveHandTo: {pitch: 0.25, speed: 0.2, tolerance: 0.02}
      # closing first at 8 N until the pads touch, then squeezing: pads arriving fast at 30 N can push
      # through a hollow container's 4 mm wall (the oil bottle then stays on the finger at release)
      ShapeGripper: {force: 30.0, min_opening: 0.008, touch_force: 8.0, open_margin: 0.01, tare_wait: 0.3}
      VisualServo: {pitch: 0.25, max_correction: 0.06, look_time: 0.3, steps: 1, speed: 0.08, tolerance: 0.02,
                    shorten: 0.03, shorten_step: 0.01, line_tolerance: 0.015}  # up to 3 cm less deep where the arm cannot go further
      BackOffHand: {distance: 0.15, speed: 0.2, timeout: 5.0}
      # base_half_*: the base's 50 x 50 cm footprint, kept furniture_gap from the map's furniture
      RepositionBase: {forward: 0.6, lateral: 0.12, inside_lateral: 0.25, max_advance: &max_advance 0.42,
                       reach_slack: &reach_slack 0.03, max_retreat: 0.3, max_shift: 0.8,
                       base_half_length: &base_half_length 0.25, base_half_width: &base_half_width 0.25,
                       furniture_gap: &furniture_gap 0.01, deadband: 0.01, speed: 0.5, timeout: 20.0}
      CarryPose: {forward: 0.42, lateral: 0.12, height: 1.12, pitch: 0.25, speed: 0.25, tolerance: 0.03}
      # a hand carrying something while the other grasps moves 0.2 m to its side (inside the base's
      # footprint): the grasping arm then reaches past it (the right hand to a bowl's rim, the left carrying a cup)
      MakeRoom: {forward: 0.42, lateral: 0.2, height: 1.12, speed: 0.25, tolerance: 0.03}
      GraspObject: {pregrasp: 0.12, pregrasp_rise: 0.02, grasp_above: 0.015, approach_speed: 0.3,
                    pregrasp_speed: 0.2, servo_speed: 0.08, force: 30.0, lift: 0.08, lift_speed: 0.15,
                    # a rim (4 mm wall) is squeezed at 15 N (at 18 N and more the pads can push through
                    # it), 3 cm below the model's rim point: more pad overlap, less tilt of the bowl
                    descend_speed: 0.08, rim_force: 15.0, rim_above: -0.03}
      MovePlatformToLandmark: {speed: 0.5, timeout: 90.0}
      FollowPath: {speed: 0.5, segment_timeout: 40.0, timeout: 90.0}
      # above/hover: the grasp point's height over where it is when the object stands on the spot
      PlaceObject: {above: 0.1, hover: 0.006, grasp_above: 0.015, carry_speed: 0.25, lower_speed: 0.05,
                    settle: 0.3, withdraw: 0.12, withdraw_up: 0.12, rise: 0.15,
                    rim_above: -0.03,  # as GraspObject's
                    above_tolerance: 0.05}  # the lying whisk levers the hand ~2.5 cm down: lowering ends on contact anyway
      # hand_half_width: the palm is 15 cm across its fingers; hand_below: the pads reach 3 cm
      # below the grasp point; arm_reach: palm and forearm come down within 30 cm behind the object
      ChoosePlacement: {clearance: 0.12, margin: 0.08, grid: 0.05, forward: 0.6, lateral: 0.12,
                        default_height: 0.1, wide_gap: 0.0, edge_gap: 0.03, top_clearance: 0.04,  # as SelectArm's
                        hand_half_width: 0.08, hand_below: 0.04, arm_reach: 0.3, clear_gap: 0.04,
                        subregion_gap: 0.06,  # a placed object ends up to 3-4 cm off its spot
                        # RepositionBase's: spots the base cannot step near enough to come last
                        max_advance: *max_advance, reach_slack: *reach_slack, base_half_length: *base_half_length,
                        base_half_width: *base_half_width, furniture_gap: *furniture_gap}
      HandOver: {offer_speed: 0.2, max_advance: 0.35, wait: 4.0, withdraw: 0.12}
      HandoverPoint: {reach: 0.95, side: 0.15, height: 1.0, clearance: 0.08}  # room for the palm under it
      VerifyHandover: {look_time: 0.5, radius: 0.15, min_height: 0.85, lost_sigma: 0.3, stand_margin: 0.02}
      Pour: {carry_speed: 0.15, hold: 2.5, tilt_duration: 1.5, min_share: 0.8, raise: 0.1}
      # as the simulator's ground truth counts it (sim.ground_truth.MIN_PARTICLES)
      # weight_confidence: the share of weight-only pour judgements the skills bench found
      # right at 9b18b36 (46 of 48; the two wrong ones had grains miss the bowl out of view)
      VerifyPour: {min_contained: 3, weight_confidence: 0.96}
      # the mouth 8.5 cm short of the bowl's centre: corn poured >= 11/12 with the hand 10-16
      # cm out, oil >= 7/8 with it 14-18 cm out; clear 3 cm over the rim (the bottle sits
      # ~2 cm lower in the hand than its grasp point says, and snagged the rim at 0) or over
      # the bowl's base for a bottle lowered beside the rim, 1 cm off it (gap)
      PourPoint: {height: 0.14, lead: 0.085, angle: 2.3, roll_joint: wrist_roll, clear: 0.03, gap: 0.01,
                  max_target_tilt: 0.5}
      Stir: {above: 0.16, depth: 0.05, lift: 0.08, carry_speed: 0.2, dip_speed: 0.05}  # the whisk's end crosses the rim 4 cm over it
      ToolPoint: {reach: 0.1, pitch: 0.25}  # reach: for a tool whose model does not give it
      StirCircles: {radius: 0.025, turns: 2, points: 8, pitch: 0.25, speed: 0.1, tolerance: 0.03}
      # press: the grasp point 5 mm below where it is with the sponge resting on the patch, so that
      # the sponge is pressed onto it (at +3 cm it stroked the air: no contact with the counter)
      Wipe: {above: 0.1, press: -0.005, carry_speed: 0.2, lower_speed: 0.05}
      WipeStrokes: {length: &stroke 0.2, strokes: 4, speed: 0.1, tolerance: 0.04}
      # the band looked at: what the strokes can sweep, with slack for where the sponge sits
      # in the hand; floor, contrast: the stain camera reads 2 % of clean points stained and
      # 90 % of stained ones (sim.stain_camera); min_clean: of one stroke's strip
      VerifyWipe: {length: *stroke, slack: 0.05, min_view: 0.5, floor: 0.02, contrast: 0.88, min_clean: 0.8}
      # the fridge door: a 0.7 m panel hinged on the left, handle at 1.0-1.3 m
      OpenDoor: {pregrasp: 0.1, approach_speed: 0.35, grasp_speed: 0.08, grasp_back: 0.01, pull_angle: 0.8, open_angle: 1.85,
                 retract: 0.15, done_angle: 1.4, tuck: 1.0}
      # door motions sped up toward 30 s of robot time (were 33-37 s; over the 50 bench seeds
      # open takes at most 29.2 s, close 29.6 s); the free arm tucks in 1 s (tuck);
      # after the swing the base backs the open fingers 15 cm off the handle (retract), and
      # the grasp stops 1 cm short of the bar (grasp_back: at its centre the fingertips
      # rubbed on the panel as they closed)
      # the handle of the open door: a pre-grasp 20 cm out first, then 10 cm, then onto it
      CloseDoor: {arm_angle: 0.8, close_angle: 0.05, retract: 0.1, pregrasp: 0.1, far_pregrasp: 0.2,
                  approach_speed: 0.35, grasp_speed: 0.08, handle_tolerance: 0.03, grip_force: 30.0, tuck: 1.0}
      SwingStance: {back: 0.86, side: -0.03}
      DoorStance: {back: 0.81, side: -0.03}
      PerceiveDoor: {open_angle: 0.3}
      LocateHandle: {look_time: 0.3}
      DriveTo: {speed: 0.6, timeout: 20.0}
      PullHandle: {step: 0.08, speed: 0.2, tolerance: 0.05, settle: 0.2, min_opening: 0.008}
      PushPanel: {radius: 0.5, offset: 0.09, beyond: 0.3, height: 1.0, step: 0.1, speed: 0.2, tolerance: 0.05,
                  settle: 0.2}
      VerifyDoor: {open_angle: 0.3, look_time: 0.5}
      RotateWithDoor: {step: 0.1, speed: 0.4, timeout: 10.0, min_opening: 0.008}
      ReturnToLandmark: {clearance: 0.6, speed: 0.6, timeout: 20.0}
      DriveAround: {clearance: 0.6, speed: 0.6, timeout: 20.0}
