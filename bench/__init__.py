"""Benchmarks: one script per benchmark, each run from the repository root as
``python -m bench.NAME`` and writing its figures to docs/BENCHMARKS.md (:mod:`bench.report`)."""
