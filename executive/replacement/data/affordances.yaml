# Verbs a request may attach to an object, and which classes afford them in which role.
# Read by executive/replacement/strategies/affordance.py; nothing here is evaluated as code.
#
# The dissertation mined <object, affordance, role, score> tuples from text ("cut with a
# knife": knife is the instrument of cut). Here the same tuples come from the bddl
# taxonomy: a class affords VERB in ROLE when it is (or descends from) a class listed
# under `under`, or has one of the bddl abilities under `abilities`, and is not under
# `not_under`. Packaged goods afford what their content affords (a juice carton is
# drunk from: its content orange_juice is a beverage).
#
# roles: patient (what the verb acts on: the juice that is drunk) and instrument (what
# it is done with: the mug one drinks from).
verbs:
  drink:
    patient: {under: [beverage]}
    instrument: {under: [drinking_vessel, cup, glass]}
  pour:
    patient: {under: [liquid, ingredient], abilities: [liquid]}
    instrument: {under: [pourable]}
  cut:
    patient: {abilities: [sliceable, diceable]}
    instrument: {abilities: [slicer]}
  stir:
    patient: {under: [ingredient]}
    instrument: {abilities: [mixingTool], not_under: [knife]}
  wipe:
    patient: {under: [table, counter, sideboard]}
    instrument: {abilities: [particleRemover]}
  eat:
    patient: {under: [food], not_under: [beverage, liquid]}
    instrument: {under: [cutlery, flatware, bowl]}
  fill:
    patient: {abilities: [fillable]}
  serve:
    instrument: {under: [flatware, bowl, tray]}
  cook:
    patient: {abilities: [cookable]}
  sit:
    instrument: {under: [seat]}
