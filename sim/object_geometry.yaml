# The simulator's own geometry of each object class: what the world is built from.
#
# The robot's prior knowledge (knowledge/data/object_models.yaml) is what the robot
# believes about a class; this file is how objects of the class are in the simulated
# world. The two agree today because this file was written from the robot's models; they
# may differ, and the world may hold classes the robot has no model for.
#
# kind: box (half extents x, y, z), cylinder or open_cylinder (radius, half height; an
# open cylinder holds grains), capsule (radius, half length). mass [kg]; rgba the class's
# own colour (an instance named red_/green_/blue_ is painted in that colour instead);
# place_quat (w, x, y, z): how an object of the class rests when set down.
classes:
  bowl: {kind: open_cylinder, dims: [0.12, 0.06], mass: 0.6, rgba: [0.9, 0.85, 0.6, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  can_of_corn: {kind: open_cylinder, dims: [0.037, 0.055], mass: 0.45, rgba: [0.2, 0.6, 0.25, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  chair: {kind: box, dims: [0.22, 0.22, 0.45], mass: 5.0, rgba: [0.7, 0.7, 0.7, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  cooking_oil_bottle: {kind: open_cylinder, dims: [0.035, 0.13], mass: 0.95, rgba: [0.85, 0.8, 0.3, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  cup: {kind: cylinder, dims: [0.04, 0.05], mass: 0.25, rgba: [0.8, 0.8, 0.8, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  milk_carton: {kind: box, dims: [0.035, 0.035, 0.1], mass: 1.05, rgba: [0.95, 0.95, 1.0, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  mug: {kind: cylinder, dims: [0.04, 0.05], mass: 0.3, rgba: [0.8, 0.8, 0.8, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  orange_juice_carton: {kind: box, dims: [0.035, 0.035, 0.1], mass: 1.05, rgba: [1.0, 0.6, 0.1, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  plate: {kind: cylinder, dims: [0.13, 0.012], mass: 0.45, rgba: [0.95, 0.95, 0.92, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  sponge: {kind: box, dims: [0.055, 0.035, 0.02], mass: 0.02, rgba: [0.95, 0.85, 0.2, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  water_glass: {kind: cylinder, dims: [0.035, 0.06], mass: 0.2, rgba: [0.7, 0.7, 0.7, 1.0], place_quat: [1.0, 0.0, 0.0, 0.0]}
  whisk: {kind: cylinder, dims: [0.03, 0.14], mass: 0.12, rgba: [0.7, 0.7, 0.75, 1.0], place_quat: [0.7071067811865476, 0.0, 0.7071067811865476, 0.0]}
