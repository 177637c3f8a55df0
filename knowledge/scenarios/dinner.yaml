# The dinner scenario: a kitchen and dining area after the dissertation's evaluation
# (chapter 7.3.2). Names are fixed (ARCHITECTURE.md); tests and goal files rely on them.
# Units: metres, radians. x to the east, y to the north, z up; the floor is z = 0.
scenario: dinner
description: >-
  Kitchen with fridge, sideboard and counter, and a dining table with two place settings.
  The robot starts at the sideboard; juice, milk, corn and oil are in the closed fridge;
  the robot has seen everything before except the corn and the oil.

world:
  furniture:
    - {name: fridge, class: electric_refrigerator, position: [-2.0, 2.1], yaw: 0.0, size: [0.7, 0.7, 1.8]}
    - {name: sideboard, class: sideboard, position: [0.0, 2.1], yaw: 0.0, size: [1.4, 0.5, 0.9]}
    - {name: counter, class: counter, position: [2.0, 2.1], yaw: 0.0, size: [1.6, 0.6, 0.9]}
    - {name: dining_table, class: table, position: [0.5, -1.0], yaw: 0.0, size: [1.4, 0.8, 0.75]}
    - {name: chair, class: chair, position: [2.9, 1.2], yaw: 0.0, size: [0.45, 0.45, 0.9], movable: true}

  doors:
    - {name: fridge_door, of: fridge, side: front, hinge: left, open: false}

  # Navigation landmarks (stand_at: where the robot base stands, facing the furniture) and
  # placement regions (surface: a footprint on top of a furniture or shelf, at a height).
  locations:
    - name: fridge
      class: electric_refrigerator
      stand_at: [-2.0, 1.05, 1.5708]
    - name: fridge_shelf
      class: fridge_interior
      reached_from: fridge
      behind: fridge_door
      surface: {center: [-2.0, 2.1], size: [0.56, 0.56], height: 0.95}
    - name: sideboard
      class: sideboard
      stand_at: [0.0, 1.3, 1.5708]
      surface: {center: [0.0, 2.1], size: [1.4, 0.5], height: 0.9}
    - name: counter
      class: counter
      stand_at: [2.0, 1.25, 1.5708]
      surface: {center: [2.0, 2.1], size: [1.6, 0.6], height: 0.9}
    - name: dining_table
      class: table
      stand_at: [0.5, -0.15, -1.5708]
      surface: {center: [0.5, -1.0], size: [1.4, 0.8], height: 0.75}
    - name: placesetting_1
      class: placesetting
      reached_from: dining_table
      part_of: dining_table
      surface: {center: [0.2, -0.8], size: [0.34, 0.34], height: 0.75}
    - name: placesetting_2
      class: placesetting
      reached_from: dining_table
      part_of: dining_table
      surface: {center: [0.8, -0.8], size: [0.34, 0.34], height: 0.75}

  # Travel between landmarks; weights default to the straight-line distance.
  paths:
    - [sideboard, fridge]
    - [sideboard, counter]
    - [sideboard, dining_table]
    - [counter, dining_table]
    - [fridge, dining_table]

  agents:
    - {name: robot, kind: robot, at: sideboard, hands: [left_hand, right_hand]}
    - name: human
      kind: human
      pose: [0.5, -1.85, 1.5708]
      at: dining_table
      hands: [human_hand]
      # What the simulated human answers when asked where something is.
      knows:
        corn: fridge_shelf
        oil: fridge_shelf

  objects:
    - {name: red_cup, class: cup, on: sideboard, xy: [-0.5, 2.05]}
    - {name: green_cup, class: cup, on: sideboard, xy: [-0.3, 2.05]}
    - {name: plate_1, class: plate, on: sideboard, xy: [0.05, 2.1]}
    - {name: plate_2, class: plate, on: sideboard, xy: [0.4, 2.1]}
    - {name: blue_cup, class: cup, on: counter, xy: [1.45, 2.05]}
    - {name: salad_bowl, class: bowl, on: counter, xy: [1.85, 2.1]}
    - {name: sponge, class: sponge, on: counter, xy: [2.3, 2.05]}
    - {name: whisk, class: whisk, on: counter, xy: [2.55, 2.05], yaw: 1.5708}
    - {name: juice, class: orange_juice_carton, on: fridge_shelf, xy: [-2.2, 2.05]}
    - {name: milk, class: milk_carton, on: fridge_shelf, xy: [-2.07, 2.05]}
    - {name: corn, class: can_of_corn, on: fridge_shelf, xy: [-1.93, 2.05], particles: 12, particle_rgba: [0.95, 0.85, 0.1, 1.0]}
    - {name: oil, class: cooking_oil_bottle, on: fridge_shelf, xy: [-1.8, 2.05], particles: 8}

# What the robot believes at the start: it looked around 10 minutes ago and has seen every
# object except the corn and the oil. Fields left out take the world's values.
beliefs:
  time: 600.0
  robot: {at: sideboard}
  doors: {fridge_door: false}
  default: {seen_ago: 600.0, sigma: 0.03, existence: 0.9}
  objects:
    - {name: red_cup}
    - {name: green_cup}
    - {name: plate_1}
    - {name: plate_2}
    - {name: blue_cup}
    - {name: salad_bowl}
    - {name: sponge}
    - {name: whisk}
    - {name: juice}
    - {name: milk}
  # Earlier sightings for long-term memory (common places). `at` is seconds on the
  # robot's clock; negative times are before this session.
  observations:
    - {class: cup, instance: red_cup, on: sideboard, xy: [-0.48, 2.06], at: -86400.0}
    - {class: cup, instance: red_cup, on: sideboard, xy: [-0.52, 2.04], at: -43200.0}
    - {class: cup, instance: green_cup, on: sideboard, xy: [-0.31, 2.07], at: -43200.0}
    - {class: bowl, instance: salad_bowl, on: counter, xy: [1.86, 2.09], at: -86400.0}
    - {class: bowl, instance: salad_bowl, on: counter, xy: [1.83, 2.12], at: -43200.0}
    - {class: orange_juice_carton, instance: juice, on: fridge_shelf, xy: [-2.19, 2.04], at: -86400.0}
    - {class: milk_carton, instance: milk, on: fridge_shelf, xy: [-2.05, 2.06], at: -86400.0}
