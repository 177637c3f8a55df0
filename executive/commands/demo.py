"""``taskexec demo``: the dinner scenario end to end (grows with each part that lands)."""
