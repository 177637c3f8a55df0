# The kitchen operators (Object-Action Complexes) of taskexec's dinner domain.
#
# Each operator is a planning operator (typed parameters, a PDDL precondition, effect
# literals) linked to the statechart that executes it. `observable: false` marks effects
# that no sensor sees: the execution monitor writes them into memory as relations instead
# of checking them.
#
# Vocabulary: the predicates of the architecture document (robotAt, objectAt, inHand,
# handEmpty, graspable, open, behind, contains, mixed, cleaned) plus:
#   hasHand(?a - agent, ?h - hand): which agent a hand belongs to, so that the robot never
#     plans to grasp with the human's hand;
#   isLandmark(?l), reachableFrom(?place ?landmark): the robot stands at landmarks only
#     (robotAt holds for exactly one), and reaches a placement (fridge_shelf,
#     placesetting_1) or a landmark's own surface from its landmark (static facts of the
#     navigation graph);
#   humanAt(?p - human, ?l): the landmark where the person is met for a handover;
#   outOfReach(?h - hand, ?l): the hand cannot work at ?l (behind a hinged door only the
#     hand on the hinge side reaches in: the open panel blocks the other side's approach);
#   requested(?o, ?hh): the request asks for ?o in the person's hand ?hh (a handover is
#     never a way to free a robot hand);
#   mixingTool(?o), particleRemover(?o): the object's class has that bddl ability (what
#     one stirs with, what one wipes with; the affordance table's stir/wipe instruments).
# Locations behind a door (fridge_shelf behind fridge_door) can only be reached while the
# door is open.
# Doors are opened and closed with both hands empty: the base backs off in an arc while
# one arm pulls, and whatever the other hand carries swings into the door or drops (seen
# in the simulator: a carried whisk fell while the other hand opened the fridge).
#
# `inputs` maps parameters onto the inputs of the operator's statechart: the OAC executor
# passes `?o` of a grasp step as the chart's input `object`. Parameters not named there
# (the robot, the start of a move) are not passed. Quote the variables: in a YAML flow
# mapping an unquoted `?o` is read as the key `o`. An operator of your own needs its entry
# here (or in a file of its own) and its chart, nothing else.
#
# Loaded with knowledge.longterm.load_operator_file; trial and success counts are not
# written here, they are learned and kept in the long-term store.
version: 1
operators:
  - name: move
    statechart: MovePlatformToLandmark
    inputs: {"?to": target}
    cost: 2.0
    parameters: "?r - robot ?from - location ?to - location"
    precondition: "(and (robotAt ?r ?from) (isLandmark ?to))"
    effects:
      - {literal: "(robotAt ?r ?to)", observable: true}
      - {literal: "(not (robotAt ?r ?from))", observable: true}

  - name: grasp
    statechart: GraspObject
    inputs: {"?h": hand, "?o": object, "?l": location}
    parameters: "?r - robot ?h - hand ?o - graspable ?l - location"
    precondition: >-
      (and (exists (?b - location) (and (robotAt ?r ?b) (reachableFrom ?l ?b)))
           (hasHand ?r ?h) (handEmpty ?h) (objectAt ?o ?l) (graspable ?o ?h) (not (outOfReach ?h ?l))
           (forall (?d - door) (imply (behind ?l ?d) (open ?d))))
    effects:
      - {literal: "(inHand ?o ?h)", observable: true}
      - {literal: "(not (handEmpty ?h))", observable: true}
      - {literal: "(not (objectAt ?o ?l))", observable: true}

  - name: place
    statechart: PlaceObject
    inputs: {"?h": hand, "?o": object, "?l": location}
    parameters: "?r - robot ?h - hand ?o - graspable ?l - location"
    precondition: >-
      (and (exists (?b - location) (and (robotAt ?r ?b) (reachableFrom ?l ?b))) (hasHand ?r ?h) (inHand ?o ?h)
           (not (outOfReach ?h ?l)) (forall (?d - door) (imply (behind ?l ?d) (open ?d))))
    effects:
      - {literal: "(objectAt ?o ?l)", observable: true}
      - {literal: "(handEmpty ?h)", observable: true}
      - {literal: "(not (inHand ?o ?h))", observable: true}

  - name: open
    statechart: OpenDoor
    inputs: {"?h": hand, "?d": door, "?l": location}
    parameters: "?r - robot ?h - hand ?d - door ?l - location"
    precondition: >-
      (and (exists (?b - location) (and (robotAt ?r ?b) (reachableFrom ?l ?b)))
           (hasHand ?r ?h) (handEmpty ?h) (behind ?l ?d) (not (outOfReach ?h ?l)) (not (open ?d))
           (forall (?k - hand) (imply (hasHand ?r ?k) (handEmpty ?k))))
    effects:
      - {literal: "(open ?d)", observable: true}

  - name: close
    statechart: CloseDoor
    inputs: {"?h": hand, "?d": door, "?l": location}
    parameters: "?r - robot ?h - hand ?d - door ?l - location"
    precondition: >-
      (and (exists (?b - location) (and (robotAt ?r ?b) (reachableFrom ?l ?b)))
           (hasHand ?r ?h) (handEmpty ?h) (behind ?l ?d) (not (outOfReach ?h ?l)) (open ?d)
           (forall (?k - hand) (imply (hasHand ?r ?k) (handEmpty ?k))))
    effects:
      - {literal: "(not (open ?d))", observable: true}

  - name: pour
    statechart: Pour
    inputs: {"?h": hand, "?src": source, "?dst": target, "?x": ingredient}
    parameters: "?r - robot ?h - hand ?src - pourable ?dst - receptacle ?x - ingredient ?l - location"
    precondition: >-
      (and (exists (?b - location) (and (robotAt ?r ?b) (reachableFrom ?l ?b)))
           (hasHand ?r ?h) (inHand ?src ?h) (objectAt ?dst ?l) (contains ?src ?x))
    effects:
      - {literal: "(contains ?dst ?x)", observable: true}
      # what is poured in is not mixed in yet: stirring comes after the last pour
      - {literal: "(not (mixed ?dst))", observable: false}

  - name: stir
    statechart: Stir
    inputs: {"?h": hand, "?tool": tool, "?c": container}
    parameters: "?r - robot ?h - hand ?tool - graspable ?c - container ?l - location"
    precondition: >-
      (and (exists (?b - location) (and (robotAt ?r ?b) (reachableFrom ?l ?b)))
           (hasHand ?r ?h) (inHand ?tool ?h) (mixingTool ?tool) (objectAt ?c ?l)
           (exists (?x - ingredient) (contains ?c ?x)))
    effects:
      - {literal: "(mixed ?c)", observable: false}

  - name: handover
    statechart: HandOver
    inputs: {"?h": hand, "?o": object, "?hh": receiver}
    parameters: "?r - robot ?h - hand ?o - graspable ?human - human ?hh - hand ?l - location"
    precondition: >-
      (and (robotAt ?r ?l) (humanAt ?human ?l) (hasHand ?r ?h) (inHand ?o ?h)
           (hasHand ?human ?hh) (handEmpty ?hh) (requested ?o ?hh))
    effects:
      - {literal: "(inHand ?o ?hh)", observable: true}
      - {literal: "(not (inHand ?o ?h))", observable: true}
      - {literal: "(handEmpty ?h)", observable: true}
      - {literal: "(not (handEmpty ?hh))", observable: true}

  - name: wipe
    statechart: Wipe
    inputs: {"?h": hand, "?sponge": tool, "?l": location}
    parameters: "?r - robot ?h - hand ?sponge - graspable ?l - location"
    precondition: >-
      (and (exists (?b - location) (and (robotAt ?r ?b) (reachableFrom ?l ?b)))
           (hasHand ?r ?h) (inHand ?sponge ?h) (particleRemover ?sponge))
    effects:
      - {literal: "(cleaned ?l)", observable: false}
