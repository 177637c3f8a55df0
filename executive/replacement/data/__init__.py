"""Data files of the replacement strategies (a package so that wheels ship them).

``common_sense_locations.json``: (object, relation, location) counts mined from bddl by
``python -m executive.replacement.common_sense_mining``. ``affordances.yaml``: the verb table of the
affordance strategy.
"""
