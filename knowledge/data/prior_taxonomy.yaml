# How the object-class taxonomy is built from bddl's generated_data (BEHAVIOR-1K's
# WordNet-based hierarchy). Read by knowledge/prior/taxonomy_import.py; see
# knowledge/data/README.md for the resulting class names of the dinner scenario.
#
# Nothing here is evaluated as code: rules are lists of synset ids, bddl ability names
# and name patterns (regular expressions matched against the synset id).

# Subtrees imported whole (every descendant), plus every ancestor of every imported class.
import_roots:
  - food.n.01               # solid food
  - food.n.02               # nutrients, ingredients
  - beverage.n.01
  - container.n.01
  - furniture.n.01
  - appliance.n.02
  - home_appliance.n.01
  - white_goods.n.01        # refrigerator, dishwasher
  - kitchen_appliance.n.01
  - tableware.n.01          # crockery, cutlery, flatware
  - utensil.n.01            # kitchen utensils (whisk, ...)
  - grocery.n.02            # packaged food: can of corn, bottle of oil, ...
  - cleaning_implement.n.01
  - absorbent_material.n.01 # sponge
  - cleansing_agent.n.01
  - substance.n.01          # oils, water, detergents (what is poured)
  - implement.n.01
  - device.n.01
  - commodity.n.01          # consumer goods

# Single synsets imported in addition (with their ancestors).
import_extra:
  - countertop.n.01
  - door.n.01
  - location.n.01
  - shelf.n.01

# Explicit synset -> name bindings; they win over the lowest-sense-number rule.
names:
  plate.n.04: plate           # the dinner plate (plate.n.02 is a structural plate)
  table.n.02: table           # the furniture (table.n.01 is a table of data)
  bowl.n.01: bowl
  glass.n.02: glass
  counter.n.01: counter
  object.n.01: physical_object  # "object" is PDDL's root type

# Capability and location classes, with fixed names. `synset` binds the name to an
# imported bddl class (that class *is* the capability); otherwise a new class is made
# under `parents`. `parents` are added to the class in both cases.
capabilities:
  graspable: {parents: [physical_entity], label: graspable object}
  container: {synset: container.n.01}
  pourable: {parents: [container], label: pourable container, synonyms: [pourer]}
  receptacle: {synset: receptacle.n.01, parents: [container]}
  ingredient: {parents: [physical_entity], label: ingredient}
  door: {synset: door.n.01}
  location: {synset: location.n.01, label: location, synonyms: [place]}
  table: {synset: table.n.02, parents: [location]}
  counter: {synset: counter.n.01, parents: [location], synonyms: [countertop, kitchen_counter, worktop]}
  sideboard: {parents: [furniture, location], label: sideboard, synonyms: [buffet, credenza]}
  placesetting: {parents: [location], label: place setting, synonyms: [place_setting, setting, cover]}
  fridge_interior: {parents: [location], label: fridge interior, synonyms: [fridge_shelf, refrigerator_shelf]}
  furniture: {synset: furniture.n.01}
  agent: {parents: [physical_entity], label: agent}
  robot: {parents: [agent], label: robot}
  human: {parents: [agent], label: human, synonyms: [person, user]}
  hand: {parents: [physical_entity], label: hand, synonyms: [gripper]}

# Extra parents for single classes (after the names are assigned: use synset ids).
extra_parents:
  countertop.n.01: [counter]          # a countertop is where the counter is used
  electric_refrigerator.n.01: [furniture]

# Rules that add capability parents, applied in this order. A rule matches a class when
# every given condition holds:
#   under:       the class is (or descends from) one of these synsets
#   not_under:   it is not (and does not descend from) any of these synsets
#   any:         it has at least one of these bddl abilities
#   all:         it has all of these abilities
#   none:        it has none of these abilities
#   pattern:     its synset id matches one of these regular expressions
#   not_pattern: its synset id matches none of these
#   capability:  it already has all of these capabilities (from earlier rules)
# A class that is or descends from the capability itself is left alone.
rules:
  - capability_to_add: container
    any: [fillable]
  - capability_to_add: container       # packaged goods hold what they are named after
    pattern: ['^(bottle|carton|can|jar|box|bag|jug|packet|tin|bowl|cup)__of__', '__(bottle|carton|can|jar|jug|tin|box|shaker|dispenser)\.n\.']
  - capability_to_add: graspable       # rigid, small (not part of the scene) kitchen things
    under: [container.n.01, tableware.n.01, utensil.n.01, grocery.n.02, food.n.01, food.n.02, cleaning_implement.n.01]
    any: [rigidBody]
    none: [sceneObject]
  - capability_to_add: graspable       # soft things such as sponges
    under: [absorbent_material.n.01]
    any: [softBody, deformable]
  - capability_to_add: pourable        # what a robot can hold and pour from
    capability: [graspable, container]
    not_under: [flatware.n.01]         # plates hold food but are not poured from
  - capability_to_add: receptacle      # open containers one pours into (not packaged goods)
    capability: [graspable, container]
    any: [fillable]
    not_pattern: ['^(bottle|carton|can|jar|box|bag|jug|packet|tin)__of__', '__(bottle|carton|can|jar|jug|tin|box|shaker|dispenser)\.n\.', '^(bottle|carton|can|jar|jug|tin|shaker|dispenser)\.n\.']
  - capability_to_add: ingredient      # liquid or particle food
    under: [food.n.01, food.n.02, beverage.n.01, edible_fat.n.01]
    any: [liquid, substance, physicalSubstance]
  - capability_to_add: ingredient      # loose solid food that is poured (kernels, grains)
    pattern: ['^corn\.n\.03$', '^sweet_corn\.n\.02$', '^rice\.n\.01$', '^sugar\.n\.01$']

# Extra synonyms for single classes, used by language grounding.
synonyms:
  electric_refrigerator.n.01: [fridge, refrigerator]
  orange_juice__carton.n.01: [juice, juice_carton, juice_box]
  milk__carton.n.01: [milk]
  can__of__corn.n.01: [corn, corn_can, tin_of_corn]
  cooking_oil__bottle.n.01: [oil, oil_bottle, bottle_of_oil]
  cup.n.01: [mug]
  bowl.n.01: [salad_bowl]
  soft_drink.n.01: [soda, pop, soft_drink]
