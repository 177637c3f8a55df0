"""Earlier goals stay protected unless contradicted; every undo says why."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from domains.goal import parse_formula
from executive.monitor.protection import GoalLedger, contradiction, ground_literals


def lit(text):
    return ground_literals(parse_formula(text))[0]


def test_same_object_elsewhere_contradicts():
    why = contradiction(lit("(objectAt bowl sideboard)"), lit("(objectAt bowl dining_table)"))
    assert why == "the new request wants bowl at dining_table"
    assert contradiction(lit("(objectAt bowl sideboard)"), lit("(inHand bowl human_hand)")) is not None
    assert contradiction(lit("(objectAt bowl sideboard)"), lit("(objectAt cup dining_table)")) is None


def test_negation_contradicts_and_other_predicates_do_not():
    assert contradiction(lit("(open fridge_door)"), lit("(not (open fridge_door))")) is not None
    assert contradiction(lit("(contains bowl corn)"), lit("(contains bowl oil)")) is None


def test_ledger_keeps_only_literals_that_still_hold():
    ledger = GoalLedger()
    ledger.record(parse_formula("(and (objectAt cup table) (open fridge_door))"))
    prot = ledger.protect(parse_formula("(objectAt plate table)"), lambda f: "cup" in str(f))
    assert prot.protected == ("(objectAt cup table)",) and prot.undone == ()


def test_ledger_reports_each_undone_goal_and_forgets_it_after_the_new_one():
    ledger = GoalLedger()
    ledger.record(parse_formula("(objectAt bowl sideboard)"))
    prot = ledger.protect(parse_formula("(objectAt bowl dining_table)"), lambda f: True)
    assert prot.protected == () and [u.literal for u in prot.undone] == ["(objectAt bowl sideboard)"]
    assert "undoing the earlier goal (objectAt bowl sideboard)" in prot.undone[0].text()
    ledger.record(parse_formula("(objectAt bowl dining_table)"))
    assert ledger.literals == ("(objectAt bowl dining_table)",)


NAMES = st.sampled_from(["a", "b", "c"])


@given(NAMES, NAMES, NAMES, NAMES)
def test_contradiction_is_symmetric_for_placing(o1, l1, o2, l2):
    x, y = lit(f"(objectAt {o1} {l1})"), lit(f"(objectAt {o2} {l2})")
    assert (contradiction(x, y) is None) == (contradiction(y, x) is None)
    assert (contradiction(x, y) is not None) == (o1 == o2 and l1 != l2)
