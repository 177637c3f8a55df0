# Variant: the fridge door stands open and the robot knows it; the corn was seen before.
scenario: dinner_fridge_open
description: The fridge is open, and the robot once saw the corn on the fridge shelf.
extends: dinner
world:
  doors:
    - {name: fridge_door, open: true}
beliefs:
  doors: {fridge_door: true}
  observations:
    - {class: can_of_corn, instance: corn, on: fridge_shelf, xy: [-1.94, 2.04], at: -3600.0}
