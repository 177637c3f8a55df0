# Variant: the robot believes the green cup is on the sideboard, but someone took it away.
scenario: dinner_cup_gone
description: The green cup is believed on the sideboard but is not in the world.
extends: dinner
remove:
  objects: [green_cup]
beliefs:
  objects:
    - {name: green_cup, class: cup, on: sideboard, xy: [-0.3, 2.05]}
