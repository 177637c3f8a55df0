# Object models of the prior knowledge: shape, mass, grasps per hand, place orientation and
# default motion model of every class the robot handles in the dinner scenario.
# Read by knowledge/prior/object_models.py (format in its load_object_models docstring).
#
# Units: metres, kilograms. Object frame: origin at the centre of the bounding box, z up;
# an object stands upright when its frame is aligned with the world (place_orientation
# [1, 0, 0, 0], quaternion w, x, y, z). Shape sizes: box = half extents; cylinder =
# (radius, half height); sphere = (radius); mesh = the file's bounding box unless given.
# approach: unit direction the gripper moves in while closing in on grasp_point; side
# grasps approach along +x (from the object's -x side), top grasps along -z.
# Classes below a modelled class inherit its model (ObjectModelLibrary.get).

defaults:
  motion_model: static
  place_orientation: [1.0, 0.0, 0.0, 0.0]

models:
  cup:                      # red_cup, green_cup, blue_cup: 8 cm wide, 10 cm tall
    shape: {kind: cylinder, size: [0.04, 0.05]}
    mass: 0.25
    grasps:
      - {hand: right, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.10, grasp_point: [0.0, 0.0, 0.01]}
      - {hand: left, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.10, grasp_point: [0.0, 0.0, 0.01]}
      - {hand: right, approach: [0.0, 0.0, -1.0], pregrasp_offset: 0.08, opening: 0.10, grasp_point: [0.0, 0.0, 0.04]}

  mug:                      # a trimesh-loadable mesh; size given so loading needs no trimesh
    shape: {kind: mesh, mesh: meshes/mug.obj, size: [0.042, 0.042, 0.0475]}   # size: the bounding box (test-checked)
    mass: 0.30
    grasps:
      - {hand: right, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.10, grasp_point: [0.0, 0.0, 0.0]}
      - {hand: left, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.10, grasp_point: [0.0, 0.0, 0.0]}

  water_glass:
    shape: {kind: cylinder, size: [0.035, 0.06]}
    mass: 0.20
    grasps:
      - {hand: right, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.0]}
      - {hand: left, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.0]}

  plate:                    # plate_1, plate_2: 26 cm dinner plate, 2.4 cm tall
    shape: {kind: cylinder, size: [0.13, 0.012]}
    mass: 0.45
    # No grasp: this robot's hand has none for a flat 26 cm plate. The 12 cm hand cannot
    # close around it from the side, and from above its pads (3.5 cm below the grasp point)
    # would have to come down beside a 2.4 cm plate lying on the table (the simulator builds
    # it as a solid flat cylinder from the shape above). The rim pinch from above once listed
    # here failed every time (GraspObject on plate_1 and plate_2, seeds 0-2: "Verify: plate_1
    # is not in right_hand after the lift"). Without it the domain declares no
    # (graspable plate_1 ?h), and a goal that needs a plate moved is refused when planning,
    # naming the missing grasps, instead of failing at run time.
    grasps: []

  bowl:                     # salad_bowl: 24 cm wide, 12 cm tall, held at the rim
    shape: {kind: cylinder, size: [0.12, 0.06]}
    mass: 0.60
    grasps:
      - {hand: right, approach: [0.0, 0.0, -1.0], pregrasp_offset: 0.08, opening: 0.05, grasp_point: [0.0, -0.11, 0.05]}
      - {hand: left, approach: [0.0, 0.0, -1.0], pregrasp_offset: 0.08, opening: 0.05, grasp_point: [0.0, 0.11, 0.05]}

  orange_juice_carton:      # juice: 1 l carton
    shape: {kind: box, size: [0.035, 0.035, 0.10]}
    mass: 1.05
    grasps:
      - {hand: right, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.0]}
      - {hand: left, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.0]}

  milk_carton:              # milk: 1 l carton
    shape: {kind: box, size: [0.035, 0.035, 0.10]}
    mass: 1.05
    grasps:
      - {hand: right, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.0]}
      - {hand: left, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.0]}

  can_of_corn:              # corn: 400 g can of sweet corn kernels
    shape: {kind: cylinder, size: [0.037, 0.055]}
    mass: 0.45
    contents: {empty_mass: 0.395, portion_mass: 0.0046}   # a portion: one 4.6 g grain as poured
    grasps:
      - {hand: right, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.0]}
      - {hand: left, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.0]}

  cooking_oil_bottle:       # oil: 0.75 l bottle, held below the neck
    shape: {kind: cylinder, size: [0.035, 0.13]}
    mass: 0.95
    contents: {empty_mass: 0.913, portion_mass: 0.0046}
    grasps:
      - {hand: right, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.02]}
      - {hand: left, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.10, opening: 0.09, grasp_point: [0.0, 0.0, 0.02]}

  sponge:
    shape: {kind: box, size: [0.055, 0.035, 0.02]}
    mass: 0.02
    grasps:
      - {hand: right, approach: [0.0, 0.0, -1.0], pregrasp_offset: 0.08, opening: 0.08, grasp_point: [0.0, 0.0, 0.0]}
      - {hand: left, approach: [0.0, 0.0, -1.0], pregrasp_offset: 0.08, opening: 0.08, grasp_point: [0.0, 0.0, 0.0]}

  whisk:                    # 28 cm long; placed lying (object z along world x), grasped at the handle
    shape: {kind: cylinder, size: [0.03, 0.14]}
    mass: 0.12
    place_orientation: [0.7071068, 0.0, 0.7071068, 0.0]
    grasps:
      # opening: the hand closes on it 5.6 cm apart; 4 cm (narrower than the whisk) went unnoticed
      # while every hand opened fully, and made a pre-shaped hand take the whisk off-centre
      - {hand: right, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.08, opening: 0.08, grasp_point: [0.0, 0.0, -0.09]}
      - {hand: left, approach: [1.0, 0.0, 0.0], pregrasp_offset: 0.08, opening: 0.08, grasp_point: [0.0, 0.0, -0.09]}

  chair:                    # movable furniture: pulled or pushed at the top of the backrest (at -x)
    shape: {kind: box, size: [0.22, 0.22, 0.45]}
    mass: 5.0
    grasps:
      - {hand: right, approach: [0.0, 0.0, -1.0], pregrasp_offset: 0.10, opening: 0.05, grasp_point: [-0.20, -0.15, 0.44]}
      - {hand: left, approach: [0.0, 0.0, -1.0], pregrasp_offset: 0.10, opening: 0.05, grasp_point: [-0.20, 0.15, 0.44]}
