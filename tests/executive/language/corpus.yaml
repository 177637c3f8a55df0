# The sentence corpus of executive/language: each sentence with the structured result it
# must give on the dinner scenario's memory (tests/executive/language/test_corpus.py).
#
# Keys (all but `text` optional; a key left out must be empty in the result):
#   intent       Request.intent
#   goal         the goal text
#   commands     direct commands, "operator(param=value, ...)" with the parameters that are set
#   updates      memory updates: "SUBJECT at LOCATION" / "not (PREDICATE ARGS)" / "(PREDICATE ARGS)"
#   answer       "yes" | "no" | "replace SYMBOL" | "choose SYMBOL"
#   questions    how many clarification questions
#   unresolved   symbols for the replacement manager (classes without instances, unknown nouns)
#   affordances  symbol -> affordance
#   corrections  written -> read
#   unknown      words not understood
#   certain      false where the result rests on a choice the person did not make
#   error        true: the sentence must raise NotUnderstood
#
# Class names are not written out, so the corpus survives a change of the ontology:
#   {class:INSTANCE}  the class the scenario gives INSTANCE (red_cup -> its cup class)
#   {var:INSTANCE}    the base of a variable of that class (?cup1)
#   {word:WORDS}      a class the ontology names by the phrase's last word (corn -> can_of_corn)
#                     that has no instance in memory: a pass-through for the replacement manager
- text: bring me the juice
  intent: bring
  goal: (inHand juice human_hand)
- text: Bring me the juice.
  intent: bring
  goal: (inHand juice human_hand)
- text: bring me juice
  intent: bring
  goal: (inHand juice human_hand)
- text: bring me some juice
  intent: bring
  goal: (inHand juice human_hand)
- text: Could you please bring me the juice?
  intent: bring
  goal: (inHand juice human_hand)
- text: could you bring me the milk please
  intent: bring
  goal: (inHand milk human_hand)
- text: can you get me the milk
  intent: bring
  goal: (inHand milk human_hand)
- text: please fetch the milk
  intent: bring
  goal: (inHand milk human_hand)
- text: fetch me the milk
  intent: bring
  goal: (inHand milk human_hand)
- text: get me the green cup
  intent: bring
  goal: (inHand green_cup human_hand)
- text: give me the red cup
  intent: bring
  goal: (inHand red_cup human_hand)
- text: hand me the blue cup
  intent: bring
  goal: (inHand blue_cup human_hand)
- text: would you kindly bring me the sponge
  intent: bring
  goal: (inHand sponge human_hand)
- text: I want the juice
  intent: bring
  goal: (inHand juice human_hand)
- text: I want some milk
  intent: bring
  goal: (inHand milk human_hand)
- text: I'd like some juice
  intent: bring
  goal: (inHand juice human_hand)
- text: I would like the green cup
  intent: bring
  goal: (inHand green_cup human_hand)
- text: i need a plate
  intent: bring
  goal: (exists (?{var:plate_1}1 - {class:plate_1}) (inHand ?{var:plate_1}1 human_hand))
- text: can i have some milk
  intent: bring
  goal: (inHand milk human_hand)
- text: could i have the juice please
  intent: bring
  goal: (inHand juice human_hand)
- text: may i have the blue cup
  intent: bring
  goal: (inHand blue_cup human_hand)
- text: I'd like to drink some juice
  intent: bring
  goal: (inHand juice human_hand)
  affordances:
    juice: drink
- text: I'd like to drink some soda
  intent: bring
  goal: (inHand {word:soda} human_hand)
  unresolved:
  - '{word:soda}'
  affordances:
    '{word:soda}': drink
- text: I want to drink some milk
  intent: bring
  goal: (inHand milk human_hand)
  affordances:
    milk: drink
- text: I'd like to eat an apple
  intent: bring
  goal: (inHand {word:apple} human_hand)
  unresolved:
  - '{word:apple}'
  affordances:
    '{word:apple}': eat
- text: some juice please
  intent: bring
  goal: (inHand juice human_hand)
- text: a glass of milk please
  intent: bring
  goal: (inHand milk human_hand)
- text: bring me a cup of juice
  intent: bring
  goal: (inHand juice human_hand)
- text: robot, bring me the whisk
  intent: bring
  goal: (inHand whisk human_hand)
- text: hey robot bring me the milk
  intent: bring
  goal: (inHand milk human_hand)
- text: bring the juice to me
  intent: bring
  goal: (inHand juice human_hand)
- text: bring me the cup
  intent: bring
  goal: (exists (?{var:red_cup}1 - {class:red_cup}) (inHand ?{var:red_cup}1 human_hand))
  questions: 1
  certain: false
- text: bring me a cup
  intent: bring
  goal: (exists (?{var:red_cup}1 - {class:red_cup}) (inHand ?{var:red_cup}1 human_hand))
- text: bring me any cup
  intent: bring
  goal: (exists (?{var:red_cup}1 - {class:red_cup}) (inHand ?{var:red_cup}1 human_hand))
- text: bring me two cups
  intent: bring
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup}) (and (not (= ?{var:red_cup}1 ?{var:red_cup}2)) (inHand ?{var:red_cup}1 human_hand) (inHand ?{var:red_cup}2 human_hand)))
- text: bring me the cups
  intent: bring
  goal: (and (inHand blue_cup human_hand) (inHand green_cup human_hand) (inHand red_cup human_hand))
- text: get me two plates
  intent: bring
  goal: (exists (?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1}) (and (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (inHand ?{var:plate_1}1 human_hand) (inHand ?{var:plate_1}2 human_hand)))
- text: bring me three cups
  intent: bring
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 ?{var:red_cup}3 - {class:red_cup}) (and (not (= ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:red_cup}1 ?{var:red_cup}3)) (not (= ?{var:red_cup}2 ?{var:red_cup}3))
    (inHand ?{var:red_cup}1 human_hand) (inHand ?{var:red_cup}2 human_hand) (inHand ?{var:red_cup}3 human_hand)))
- text: bring me four cups
  intent: bring
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 ?{var:red_cup}3 ?{var:red_cup}4 - {class:red_cup}) (and (not (= ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:red_cup}1 ?{var:red_cup}3)) (not (= ?{var:red_cup}1
    ?{var:red_cup}4)) (not (= ?{var:red_cup}2 ?{var:red_cup}3)) (not (= ?{var:red_cup}2 ?{var:red_cup}4)) (not (= ?{var:red_cup}3 ?{var:red_cup}4)) (inHand ?{var:red_cup}1 human_hand) (inHand ?{var:red_cup}2
    human_hand) (inHand ?{var:red_cup}3 human_hand) (inHand ?{var:red_cup}4 human_hand)))
- text: bring me the plates
  intent: bring
  goal: (and (inHand plate_1 human_hand) (inHand plate_2 human_hand))
- text: bring me the yellow cup
  intent: bring
  goal: (inHand {word:yellow cup} human_hand)
  unresolved:
  - '{word:yellow cup}'
- text: bring me the milk and the juice
  intent: bring
  goal: (and (inHand milk human_hand) (inHand juice human_hand))
- text: bring me the juice and the milk please
  intent: bring
  goal: (and (inHand juice human_hand) (inHand milk human_hand))
- text: bring me the red cup and a plate
  intent: bring
  goal: (exists (?{var:plate_1}1 - {class:plate_1}) (and (inHand red_cup human_hand) (inHand ?{var:plate_1}1 human_hand)))
- text: brnig me the juice
  intent: bring
  goal: (inHand juice human_hand)
  corrections:
    brnig: bring
- text: bring me the jiuce
  intent: bring
  goal: (inHand juice human_hand)
  corrections:
    jiuce: juice
- text: bring me the grean cup
  intent: bring
  goal: (inHand green_cup human_hand)
  corrections:
    grean: green
- text: bring me the sponje
  intent: bring
  goal: (inHand sponge human_hand)
  corrections:
    sponje: sponge
- text: fecth me the milk
  intent: bring
  goal: (inHand milk human_hand)
  corrections:
    fecth: fetch
- text: bring me the fridge
  error: true
- text: bring me a beer
  intent: bring
  goal: (inHand {word:beer} human_hand)
  unresolved:
  - '{word:beer}'
  affordances:
    '{word:beer}': drink
- text: bring me some water
  intent: bring
  goal: (inHand {word:water} human_hand)
  unresolved:
  - '{word:water}'
- text: bring me the soda
  intent: bring
  goal: (inHand {word:soda} human_hand)
  unresolved:
  - '{word:soda}'
  affordances:
    '{word:soda}': drink
- text: bring me the corn
  intent: bring
  goal: (inHand {word:corn} human_hand)
  unresolved:
  - '{word:corn}'
- text: I'd like some corn
  intent: bring
  goal: (inHand {word:corn} human_hand)
  unresolved:
  - '{word:corn}'
- text: bring me the flibbertigibbet
  intent: bring
  goal: (inHand flibbertigibbet human_hand)
  unresolved:
  - flibbertigibbet
  unknown:
  - flibbertigibbet
  certain: false
- text: put the green cup on the table
  intent: put
  goal: (objectAt green_cup dining_table)
- text: put the green cup on the dining table
  intent: put
  goal: (objectAt green_cup dining_table)
- text: place the red cup on the sideboard
  intent: put
  goal: (objectAt red_cup sideboard)
- text: put the blue cup on the counter
  intent: put
  goal: (objectAt blue_cup counter)
- text: put the milk in the fridge
  intent: put
  goal: (objectAt milk fridge_shelf)
- text: put the juice into the fridge
  intent: put
  goal: (objectAt juice fridge_shelf)
- text: put the corn on the counter
  intent: put
  goal: (objectAt {word:corn} counter)
  unresolved:
  - '{word:corn}'
- text: put a cup on the table
  intent: put
  goal: (exists (?{var:red_cup}1 - {class:red_cup}) (objectAt ?{var:red_cup}1 dining_table))
- text: put two cups on the table
  intent: put
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup}) (and (not (= ?{var:red_cup}1 ?{var:red_cup}2)) (objectAt ?{var:red_cup}1 dining_table) (objectAt ?{var:red_cup}2 dining_table)))
- text: put the plates on the table
  intent: put
  goal: (and (objectAt plate_1 dining_table) (objectAt plate_2 dining_table))
- text: put plate 1 on placesetting 1
  intent: put
  goal: (objectAt plate_1 placesetting_1)
- text: put plate 2 on the second place setting
  intent: put
  goal: (objectAt plate_2 placesetting_2)
- text: place the first plate on the first place setting
  intent: put
  goal: (objectAt plate_1 placesetting_1)
- text: put the red cup at placesetting 2
  intent: put
  goal: (objectAt red_cup placesetting_2)
- text: bring the juice to the table
  intent: put
  goal: (objectAt juice dining_table)
- text: take the milk to the dining table
  intent: put
  goal: (objectAt milk dining_table)
- text: carry the salad bowl to the table
  intent: put
  goal: (objectAt salad_bowl dining_table)
- text: move the sponge to the sideboard
  intent: put
  goal: (objectAt sponge sideboard)
- text: put the salad bowl on the dining table
  intent: put
  goal: (objectAt salad_bowl dining_table)
- text: please put the whisk on the counter
  intent: put
  goal: (objectAt whisk counter)
- text: could you place the green cup on the table please
  intent: put
  goal: (objectAt green_cup dining_table)
- text: put the green cup on the tabel
  intent: put
  goal: (objectAt green_cup dining_table)
  corrections:
    tabel: table
- text: put the green cup
  error: true
- text: set the table for two people
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: set the table for two
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: set the table for 2 people
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: set the table for one person
  intent: set_table
  goal: (exists (?{var:red_cup}1 - {class:red_cup} ?{var:plate_1}1 - {class:plate_1} ?{var:placesetting_1}1 - {class:placesetting_1}) (and (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: Set the table for two persons, please.
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: lay the table for two
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: could you set the table for two people
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: set the table
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: set the table for three people
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 ?{var:red_cup}3 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 ?{var:plate_1}3 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 ?{var:placesetting_1}3
    - {class:placesetting_1}) (and (not (= ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:red_cup}1 ?{var:red_cup}3)) (not (= ?{var:red_cup}2 ?{var:red_cup}3)) (not (= ?{var:plate_1}1 ?{var:plate_1}2))
    (not (= ?{var:plate_1}1 ?{var:plate_1}3)) (not (= ?{var:plate_1}2 ?{var:plate_1}3)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}3)) (not
    (= ?{var:placesetting_1}2 ?{var:placesetting_1}3)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1 ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2)
    (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2) (objectAt ?{var:red_cup}3 ?{var:placesetting_1}3) (objectAt ?{var:plate_1}3 ?{var:placesetting_1}3)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: make a salad with corn and oil
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: Make a salad with corn and oil.
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: please make a salad with corn and oil
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: could you make a salad with corn and oil please
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: prepare a salad with corn and oil
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: make salad with corn and oil
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: make a salad from corn and oil
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: make a salad with corn, oil
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: make a salad with the corn and the oil
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: make a salad with corn and oil in the salad bowl
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: mix corn and oil in the bowl
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: make a salad
  error: true
- text: stir the salad
  intent: stir
  goal: (mixed salad_bowl)
- text: stir the salad with the whisk
  intent: stir
  goal: (mixed salad_bowl)
  affordances:
    whisk: stir
- text: mix the salad
  intent: stir
  goal: (mixed salad_bowl)
- text: pour the corn into the salad bowl
  intent: pour
  goal: (contains salad_bowl {word:corn})
  unresolved:
  - '{word:corn}'
  affordances:
    '{word:corn}': pour
- text: pour the oil into the bowl
  intent: pour
  goal: (contains salad_bowl {word:oil})
  unresolved:
  - '{word:oil}'
  affordances:
    '{word:oil}': pour
- text: add the corn to the salad bowl
  intent: pour
  goal: (contains salad_bowl {word:corn})
  unresolved:
  - '{word:corn}'
  affordances:
    '{word:corn}': pour
- text: clean the table
  intent: clean
  goal: (cleaned dining_table)
  affordances:
    dining_table: wipe
- text: wipe the table
  intent: clean
  goal: (cleaned dining_table)
  affordances:
    dining_table: wipe
- text: wipe the dining table with the sponge
  intent: clean
  goal: (cleaned dining_table)
  affordances:
    dining_table: wipe
    sponge: wipe
- text: clean the counter with the sponge
  intent: clean
  goal: (cleaned counter)
  affordances:
    counter: wipe
    sponge: wipe
- text: please wipe the sideboard
  intent: clean
  goal: (cleaned sideboard)
  affordances:
    sideboard: wipe
- text: clean up the table
  intent: clean
  goal: (cleaned dining_table)
  affordances:
    dining_table: wipe
- text: open the fridge
  intent: open
  goal: (open fridge_door)
- text: Open the fridge, please.
  intent: open
  goal: (open fridge_door)
- text: could you open the fridge
  intent: open
  goal: (open fridge_door)
- text: close the fridge
  intent: close
  goal: (not (open fridge_door))
- text: shut the fridge
  intent: close
  goal: (not (open fridge_door))
- text: close the fridge door
  intent: close
  goal: (not (open fridge_door))
- text: open the door of the fridge
  intent: open
  goal: (open fridge_door)
- text: open the fridge door
  intent: open
  goal: (open fridge_door)
- text: open the counter
  error: true
- text: go to the fridge
  intent: direct
  commands:
  - move(r=robot, to=fridge)
- text: go to the counter
  intent: direct
  commands:
  - move(r=robot, to=counter)
- text: move to the sideboard
  intent: direct
  commands:
  - move(r=robot, to=sideboard)
- text: drive to the dining table
  intent: direct
  commands:
  - move(r=robot, to=dining_table)
- text: go over to the fridge
  intent: direct
  commands:
  - move(r=robot, to=fridge)
- text: navigate to the counter
  intent: direct
  commands:
  - move(r=robot, to=counter)
- text: come to me
  intent: direct
  commands:
  - move(r=robot)
- text: go to the kitchen
  intent: direct
  commands:
  - move(r=robot, to=kitchen)
  unresolved:
  - kitchen
  unknown:
  - kitchen
  certain: false
- text: take the corn
  intent: direct
  commands:
  - grasp(r=robot, o={word:corn})
  unresolved:
  - '{word:corn}'
- text: take the juice
  intent: direct
  commands:
  - grasp(r=robot, o=juice)
- text: take the green cup
  intent: direct
  commands:
  - grasp(r=robot, o=green_cup)
- text: take the green cup with your left hand
  intent: direct
  commands:
  - grasp(r=robot, h=left_hand, o=green_cup)
- text: grasp the red cup with the right hand
  intent: direct
  commands:
  - grasp(r=robot, h=right_hand, o=red_cup)
- text: take the milk in your left hand
  intent: direct
  commands:
  - grasp(r=robot, h=left_hand, o=milk)
- text: pick up the sponge
  intent: direct
  commands:
  - grasp(r=robot, o=sponge)
- text: pick the sponge up
  intent: direct
  commands:
  - grasp(r=robot, o=sponge)
- text: grab the whisk
  intent: direct
  commands:
  - grasp(r=robot, o=whisk)
- text: take the juice from the fridge
  intent: direct
  commands:
  - grasp(r=robot, o=juice, l=fridge_shelf)
- text: take the cup
  intent: direct
  commands:
  - grasp(r=robot)
  questions: 1
  certain: false
- text: put down the cup
  intent: direct
  commands:
  - place(r=robot)
  questions: 1
  certain: false
- text: put down the green cup
  intent: direct
  commands:
  - place(r=robot, o=green_cup)
- text: put the green cup down
  intent: direct
  commands:
  - place(r=robot, o=green_cup)
- text: drop the sponge
  intent: direct
  commands:
  - place(r=robot, o=sponge)
- text: hand over the juice
  intent: direct
  commands:
  - handover(r=robot, o=juice, human=human, hh=human_hand)
- text: hand the juice over
  intent: direct
  commands:
  - handover(r=robot, o=juice, human=human, hh=human_hand)
- text: go to the fridge. open the fridge. take the corn.
  intent: sequence
  commands:
  - move(r=robot, to=fridge)
  - open(r=robot, d=fridge_door)
  - grasp(r=robot, o={word:corn})
  unresolved:
  - '{word:corn}'
- text: go to the fridge, open the fridge and take the corn
  intent: sequence
  commands:
  - move(r=robot, to=fridge)
  - open(r=robot, d=fridge_door)
  - grasp(r=robot, o={word:corn})
  unresolved:
  - '{word:corn}'
- text: go to the fridge, open it and take the corn
  intent: sequence
  commands:
  - move(r=robot, to=fridge)
  - open(r=robot, d=fridge_door)
  - grasp(r=robot, o={word:corn})
  unresolved:
  - '{word:corn}'
- text: go to the fridge and then open it
  intent: sequence
  commands:
  - move(r=robot, to=fridge)
  - open(r=robot, d=fridge_door)
- text: first go to the fridge, then open the fridge, then take the juice
  intent: sequence
  commands:
  - move(r=robot, to=fridge)
  - open(r=robot, d=fridge_door)
  - grasp(r=robot, o=juice)
- text: take the corn and put it on the counter
  intent: sequence
  commands:
  - grasp(r=robot, o={word:corn})
  - place(r=robot, o={word:corn}, l=counter)
  unresolved:
  - '{word:corn}'
- text: take the juice and give it to me
  intent: sequence
  commands:
  - grasp(r=robot, o=juice)
  - handover(r=robot, o=juice, human=human, hh=human_hand)
- text: go to the fridge. open the fridge. take the juice. close the fridge. go to the dining table. hand over the juice.
  intent: sequence
  commands:
  - move(r=robot, to=fridge)
  - open(r=robot, d=fridge_door)
  - grasp(r=robot, o=juice)
  - close(r=robot, d=fridge_door)
  - move(r=robot, to=dining_table)
  - handover(r=robot, o=juice, human=human, hh=human_hand)
- text: take the green cup and put it down
  intent: sequence
  commands:
  - grasp(r=robot, o=green_cup)
  - place(r=robot, o=green_cup)
- text: open the fridge and bring me the milk
  intent: sequence
  goal: (and (open fridge_door) (inHand milk human_hand))
- text: bring me the juice and close the fridge
  intent: sequence
  goal: (and (inHand juice human_hand) (not (open fridge_door)))
- text: the corn is in the fridge
  intent: tell
  updates:
  - '{word:corn} at fridge_shelf'
  unresolved:
  - '{word:corn}'
- text: The corn is in the fridge.
  intent: tell
  updates:
  - '{word:corn} at fridge_shelf'
  unresolved:
  - '{word:corn}'
- text: the oil is in the fridge
  intent: tell
  updates:
  - '{word:oil} at fridge_shelf'
  unresolved:
  - '{word:oil}'
- text: the corn is on the counter
  intent: tell
  updates:
  - '{word:corn} at counter'
  unresolved:
  - '{word:corn}'
- text: the juice is on the sideboard
  intent: tell
  updates:
  - juice at sideboard
- text: the milk is not in the fridge
  intent: tell
  updates:
  - not milk at fridge_shelf
- text: you can find the corn in the fridge
  intent: tell
  updates:
  - '{word:corn} at fridge_shelf'
  unresolved:
  - '{word:corn}'
- text: there is corn in the fridge
  intent: tell
  updates:
  - '{word:corn} at fridge_shelf'
  unresolved:
  - '{word:corn}'
- text: the fridge is closed
  intent: tell
  updates:
  - not (open fridge_door)
- text: the fridge is open
  intent: tell
  updates:
  - (open fridge_door)
- text: the fridge door is closed
  intent: tell
  updates:
  - not (open fridge_door)
- text: the fridge is not open
  intent: tell
  updates:
  - not (open fridge_door)
- text: the table is clean
  intent: tell
  updates:
  - (cleaned dining_table)
- text: the table is dirty
  intent: tell
  updates:
  - not (cleaned dining_table)
- text: the salad is mixed
  intent: tell
  updates:
  - (mixed salad_bowl)
- text: the green cup is on the table
  intent: tell
  updates:
  - green_cup at dining_table
- text: 'yes'
  intent: answer
  answer: 'yes'
- text: Yes please.
  intent: answer
  answer: 'yes'
- text: ok
  intent: answer
  answer: 'yes'
- text: sure
  intent: answer
  answer: 'yes'
- text: 'no'
  intent: answer
  answer: 'no'
- text: no thanks
  intent: answer
  answer: 'no'
- text: use the juice instead
  intent: answer
  answer: replace juice
- text: use the milk instead
  intent: answer
  answer: replace milk
- text: no, use the blue cup instead
  intent: answer
  answer: replace blue_cup
- text: take the juice instead
  intent: answer
  answer: replace juice
- text: the juice instead
  intent: answer
  answer: replace juice
- text: stop
  intent: stop
- text: Stop!
  intent: stop
- text: please stop
  intent: stop
- text: stop it
  intent: stop
- text: halt
  intent: stop
- text: cancel
  intent: stop
- text: abort
  intent: stop
- text: thank you
  error: true
- text: ''
  error: true
- text: xyzzy plugh
  error: true
- text: bring me
  error: true
- text: put the cup
  error: true
- text: the
  error: true
- text: bring bring bring
  error: true
- text: bring me the red cup
  intent: bring
  goal: (inHand red_cup human_hand)
- text: bring me the blue cup please
  intent: bring
  goal: (inHand blue_cup human_hand)
- text: please bring me the green cup
  intent: bring
  goal: (inHand green_cup human_hand)
- text: bring me the gren cup
  intent: bring
  goal: (inHand green_cup human_hand)
  corrections:
    gren: green
- text: could you bring me two plates please
  intent: bring
  goal: (exists (?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1}) (and (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (inHand ?{var:plate_1}1 human_hand) (inHand ?{var:plate_1}2 human_hand)))
- text: get me the salad bowl
  intent: bring
  goal: (inHand salad_bowl human_hand)
- text: bring me the bowl
  intent: bring
  goal: (inHand salad_bowl human_hand)
- text: give me the whisk
  intent: bring
  goal: (inHand whisk human_hand)
- text: bring me both plates
  intent: bring
  goal: (and (inHand plate_1 human_hand) (inHand plate_2 human_hand))
- text: I'd like a plate
  intent: bring
  goal: (exists (?{var:plate_1}1 - {class:plate_1}) (inHand ?{var:plate_1}1 human_hand))
- text: bring me some milk please
  intent: bring
  goal: (inHand milk human_hand)
- text: put the red cup on placesetting 1
  intent: put
  goal: (objectAt red_cup placesetting_1)
- text: put the green cup on the second place setting
  intent: put
  goal: (objectAt green_cup placesetting_2)
- text: put the blue cup and the red cup on the table
  intent: put
  goal: (and (objectAt blue_cup dining_table) (objectAt red_cup dining_table))
- text: put two plates on the dining table
  intent: put
  goal: (exists (?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1}) (and (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (objectAt ?{var:plate_1}1 dining_table) (objectAt ?{var:plate_1}2 dining_table)))
- text: put the juice on the sideboard please
  intent: put
  goal: (objectAt juice sideboard)
- text: put the milk on the counter
  intent: put
  goal: (objectAt milk counter)
- text: put the milk back in the fridge
  intent: put
  goal: (objectAt milk fridge_shelf)
- text: place the sponge on the counter
  intent: put
  goal: (objectAt sponge counter)
- text: Set the table for 2.
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: set the table for two people please
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: Make a salad with corn and oil, please.
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: make me a salad with corn and oil
  intent: make_salad
  goal: (and (contains salad_bowl {word:corn}) (contains salad_bowl {word:oil}) (mixed salad_bowl))
  unresolved:
  - '{word:corn}'
  - '{word:oil}'
  affordances:
    '{word:corn}': pour
    '{word:oil}': pour
- text: make a salad with oil and corn
  intent: make_salad
  goal: (and (contains salad_bowl {word:oil}) (contains salad_bowl {word:corn}) (mixed salad_bowl))
  unresolved:
  - '{word:oil}'
  - '{word:corn}'
  affordances:
    '{word:oil}': pour
    '{word:corn}': pour
- text: wipe the counter
  intent: clean
  goal: (cleaned counter)
  affordances:
    counter: wipe
- text: clean the dining table
  intent: clean
  goal: (cleaned dining_table)
  affordances:
    dining_table: wipe
- text: open the frige
  intent: open
  goal: (open fridge_door)
  corrections:
    frige: fridge
- text: close the fridge please
  intent: close
  goal: (not (open fridge_door))
- text: go to the sideboard
  intent: direct
  commands:
  - move(r=robot, to=sideboard)
- text: go to the table
  intent: direct
  commands:
  - move(r=robot, to=dining_table)
- text: go to the dining table
  intent: direct
  commands:
  - move(r=robot, to=dining_table)
- text: move to the fridge
  intent: direct
  commands:
  - move(r=robot, to=fridge)
- text: take the red cup
  intent: direct
  commands:
  - grasp(r=robot, o=red_cup)
- text: take the red cup with the left hand
  intent: direct
  commands:
  - grasp(r=robot, h=left_hand, o=red_cup)
- text: grasp the juice with your right hand
  intent: direct
  commands:
  - grasp(r=robot, h=right_hand, o=juice)
- text: pick up the blue cup
  intent: direct
  commands:
  - grasp(r=robot, o=blue_cup)
- text: put down the juice
  intent: direct
  commands:
  - place(r=robot, o=juice)
- text: hand over the milk
  intent: direct
  commands:
  - handover(r=robot, o=milk, human=human, hh=human_hand)
- text: go to the counter and take the sponge
  intent: sequence
  commands:
  - move(r=robot, to=counter)
  - grasp(r=robot, o=sponge)
- text: take the sponge and wipe the table
  intent: sequence
  commands:
  - grasp(r=robot, o=sponge)
  - wipe(r=robot, sponge=sponge, l=dining_table)
  affordances:
    dining_table: wipe
- text: the corn is in the refrigerator
  intent: tell
  updates:
  - '{word:corn} at fridge_shelf'
  unresolved:
  - '{word:corn}'
- text: the oil is inside the fridge
  intent: tell
  updates:
  - '{word:oil} at fridge_shelf'
  unresolved:
  - '{word:oil}'
- text: the whisk is on the counter
  intent: tell
  updates:
  - whisk at counter
- text: the fridge is shut
  intent: tell
  updates:
  - not (open fridge_door)
- text: yeah
  intent: answer
  answer: 'yes'
- text: nope
  intent: answer
  answer: 'no'
- text: use the green cup instead
  intent: answer
  answer: replace green_cup
- text: no, take the red cup instead
  intent: answer
  answer: replace red_cup
- text: put it on the table
  error: true
- text: bring me something to drink
  intent: bring
  goal: (inHand beverage human_hand)
  unresolved:
  - beverage
  affordances:
    beverage: drink
- text: I'd like something to eat
  intent: bring
  goal: (inHand food human_hand)
  unresolved:
  - food
  affordances:
    food: eat
- text: can I have something to drink please
  intent: bring
  goal: (inHand beverage human_hand)
  unresolved:
  - beverage
  affordances:
    beverage: drink
- text: I would like to drink something
  intent: bring
  goal: (inHand beverage human_hand)
  unresolved:
  - beverage
  affordances:
    beverage: drink
- text: I want something
  error: true
- text: set the table for us
  intent: set_table
  goal: (exists (?{var:red_cup}1 ?{var:red_cup}2 - {class:red_cup} ?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1} ?{var:placesetting_1}1 ?{var:placesetting_1}2 - {class:placesetting_1}) (and (not (=
    ?{var:red_cup}1 ?{var:red_cup}2)) (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (not (= ?{var:placesetting_1}1 ?{var:placesetting_1}2)) (objectAt ?{var:red_cup}1 ?{var:placesetting_1}1) (objectAt ?{var:plate_1}1
    ?{var:placesetting_1}1) (objectAt ?{var:red_cup}2 ?{var:placesetting_1}2) (objectAt ?{var:plate_1}2 ?{var:placesetting_1}2)))
  affordances:
    '{class:red_cup}': drink
    '{class:plate_1}': eat
- text: bring me anything
  error: true
- text: pass me the milk
  intent: bring
  goal: (inHand milk human_hand)
- text: get the juice for me
  intent: bring
  goal: (inHand juice human_hand)
- text: bring the red cup to the sideboard
  intent: put
  goal: (objectAt red_cup sideboard)
- text: please bring two plates to the table
  intent: put
  goal: (exists (?{var:plate_1}1 ?{var:plate_1}2 - {class:plate_1}) (and (not (= ?{var:plate_1}1 ?{var:plate_1}2)) (objectAt ?{var:plate_1}1 dining_table) (objectAt ?{var:plate_1}2 dining_table)))
- text: put a plate on each place setting
  error: true
- text: fetch teh milk
  intent: bring
  goal: (inHand milk human_hand)
  corrections:
    teh: the
- text: I'd like a cup of milk
  intent: bring
  goal: (inHand milk human_hand)
- text: could you give me the sponge
  intent: bring
  goal: (inHand sponge human_hand)
- text: wipe down the counter
  intent: clean
  goal: (cleaned counter)
  affordances:
    counter: wipe
- text: go back to the sideboard
  intent: direct
  commands:
  - move(r=robot, to=sideboard)
- text: take the plate
  intent: direct
  commands:
  - grasp(r=robot)
  questions: 1
  certain: false
- text: take plate 2
  intent: direct
  commands:
  - grasp(r=robot, o=plate_2)
- text: grab the second plate with your left hand
  intent: direct
  commands:
  - grasp(r=robot, h=left_hand, o=plate_2)
- text: put the red cup on the second placesetting
  intent: put
  goal: (objectAt red_cup placesetting_2)
- text: close it
  error: true
- text: the juice is in the fridge
  intent: tell
  updates:
  - juice at fridge_shelf
- text: the sponge is on the counter
  intent: tell
  updates:
  - sponge at counter
- text: would you mind bringing me the juice
  intent: bring
  goal: (inHand juice human_hand)
- text: Robot, please fetch the milk from the fridge.
  intent: bring
  goal: (inHand milk human_hand)
  updates:
  - milk at fridge_shelf
- text: bring me the corn from the fridge
  intent: bring
  goal: (inHand {word:corn} human_hand)
  updates:
  - '{word:corn} at fridge_shelf'
  unresolved:
  - '{word:corn}'
- text: bring the milk from the fridge to the table
  intent: put
  goal: (objectAt milk dining_table)
  updates:
  - milk at fridge_shelf
- text: get the juice out of the fridge
  intent: bring
  goal: (inHand juice human_hand)
  updates:
  - juice at fridge_shelf
- text: I'm thirsty
  intent: bring
  goal: (inHand beverage human_hand)
  unresolved:
  - beverage
  affordances:
    beverage: drink
- text: we are hungry
  intent: bring
  goal: (inHand food human_hand)
  unresolved:
  - food
  affordances:
    food: eat
- text: open the fridge, take out the corn and close the fridge
  intent: sequence
  commands:
  - open(r=robot, d=fridge_door)
  - grasp(r=robot, o={word:corn})
  - close(r=robot, d=fridge_door)
  unresolved:
  - '{word:corn}'
- text: put the corn in the bowl
  intent: pour
  goal: (contains salad_bowl {word:corn})
  unresolved:
  - '{word:corn}'
  affordances:
    '{word:corn}': pour
- text: put the oil into the salad bowl
  intent: pour
  goal: (contains salad_bowl {word:oil})
  unresolved:
  - '{word:oil}'
  affordances:
    '{word:oil}': pour
- text: put the sponge in the bowl
  error: true
- text: the corn is in the fridge, I think
  intent: tell
  updates:
  - '{word:corn} at fridge_shelf'
  unresolved:
  - '{word:corn}'
- text: bring the cup here
  intent: bring
  goal: (exists (?{var:red_cup}1 - {class:red_cup}) (inHand ?{var:red_cup}1 human_hand))
  questions: 1
  certain: false
- text: stop the robot
  intent: stop
- text: put the green cup next to the red cup
  error: true
- text: go to the bowl
  error: true
- text: yes, please bring me the juice
  intent: bring
  goal: (inHand juice human_hand)
  answer: 'yes'
- text: ok, go to the fridge
  intent: direct
  commands:
  - move(r=robot, to=fridge)
  answer: 'yes'
- text: no, use the milk instead
  intent: answer
  answer: replace milk
- text: the corn is in the fridge. bring me the corn
  intent: bring
  goal: (inHand {word:corn} human_hand)
  updates:
  - '{word:corn} at fridge_shelf'
  unresolved:
  - '{word:corn}'
- text: bring me the plates and put them on the table
  intent: sequence
  goal: (and (objectAt plate_1 dining_table) (objectAt plate_2 dining_table))
- text: bring me a plate and a cup
  intent: bring
  goal: (exists (?{var:plate_1}1 - {class:plate_1} ?{var:red_cup}1 - {class:red_cup}) (and (inHand ?{var:plate_1}1 human_hand) (inHand ?{var:red_cup}1 human_hand)))
# A fetch that a later clause takes further is a step, not a handover (the demo's first
# sub-task): only where the object ends up is the goal.
- text: fetch the salad bowl and place it on the sideboard
  intent: sequence
  goal: (objectAt salad_bowl sideboard)
- text: Please fetch the salad bowl and then place it on the dining table.
  intent: sequence
  goal: (objectAt salad_bowl dining_table)
- text: get the salad bowl and put it on the sideboard
  intent: sequence
  goal: (objectAt salad_bowl sideboard)
- text: fetch the bowl, then put it on the sideboard
  intent: sequence
  goal: (objectAt salad_bowl sideboard)
- text: bring the milk and put it on the counter
  intent: sequence
  goal: (objectAt milk counter)
- text: fetch the salad bowl and close the fridge
  intent: sequence
  goal: (and (inHand salad_bowl human_hand) (not (open fridge_door)))
