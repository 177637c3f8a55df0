# What the composite requests mean, in words the lexicon grounds (not entity names): the
# request builders of executive/language/intents.py read them, so another kitchen's words
# go here, not into code.

# "set the table for N people": at each of N distinct place settings, one of each item.
set_table:
  setting: placesetting            # the class of a place to set
  items:                            # each item: the word for it and what it is for
    - {word: cup, affordance: drink}
    - {word: plate, affordance: eat}

# "make a salad with A and B": A and B into the salad's container, then mixed.
salad:
  container: salad bowl            # the container's words, when the sentence names none
  word: salad                      # "stir the salad" means that container
