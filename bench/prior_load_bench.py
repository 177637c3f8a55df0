"""Warm-start load time of the prior knowledge (target: <= 1 s for >= 2,000 classes).

Run: ``python -m bench.prior_load_bench [--runs N]``. Builds a store once in a temporary
directory (timing the build), then opens it in fresh subprocesses: each child times
``Ontology.open`` (and the whole ``PriorKnowledge.load``) inside the process, excluding
interpreter start, and also reports time including imports. The first child warms the
OS page cache and is not counted. For comparison, one child walks owlready2's Python
entities (classes, superclasses, labels) the naive way. HermiT classification is timed
when Java is present. Figures go to docs/BENCHMARKS.md, section ``prior_load``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench.report import median, write_section

ROOT = Path(__file__).resolve().parent.parent

TARGET_S = 1.0

CHILD_LOAD = """
import json, sys, time
t0 = time.perf_counter()
from knowledge.prior import Ontology, PriorKnowledge
t1 = time.perf_counter()
onto = Ontology.open(sys.argv[1])
t2 = time.perf_counter()
n = len(onto.class_names())
anc = sum(len(onto.ancestors(c)) for c in onto.class_names())
t3 = time.perf_counter()
onto.close()
t4 = time.perf_counter()
prior = PriorKnowledge.load(sys.argv[1])
t5 = time.perf_counter()
print(json.dumps({"imports": t1 - t0, "open": t2 - t1, "classes": n, "all_ancestors": t3 - t2,
                  "prior_load": t5 - t4, "total": (t2 - t0)}))
"""

CHILD_NAIVE = """
import json, sys, time
import owlready2
from knowledge.prior.ontology import BASE_IRI
t0 = time.perf_counter()
world = owlready2.World(filename=sys.argv[1], exclusive=False)
onto = world.get_ontology(BASE_IRI)
parents = {}
for cls in onto.classes():
    parents[cls.name] = [p.name for p in cls.is_a if isinstance(p, owlready2.ThingClass)]
    list(cls.label)
t1 = time.perf_counter()
print(json.dumps({"naive": t1 - t0, "classes": len(parents)}))
"""


def _child(code: str, *args: str) -> dict[str, float]:
    out = subprocess.run(
        [sys.executable, "-c", code, *args], capture_output=True, text=True, check=True, cwd=str(ROOT)
    )
    return dict(json.loads(out.stdout.strip().splitlines()[-1]))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15, help="counted warm loads (fresh subprocesses)")
    parser.add_argument("--builds", type=int, default=3, help="builds from bddl's data")
    parser.add_argument("--no-write", action="store_true", help="do not update docs/BENCHMARKS.md")
    args = parser.parse_args(argv)

    from knowledge.prior import Ontology
    from knowledge.prior.paths import prior_store_path

    tmp = Path(tempfile.mkdtemp(prefix="prior-bench-"))
    try:
        builds = []
        for i in range(args.builds):
            home = tmp / f"build{i}"
            t = time.perf_counter()
            Ontology.build(home).close()
            builds.append(time.perf_counter() - t)
        home = tmp / "build0"
        store = prior_store_path(home)
        size_mb = store.stat().st_size / 1e6

        _child(CHILD_LOAD, str(home))  # warm-up: page cache, .pyc files
        runs = [_child(CHILD_LOAD, str(home)) for _ in range(args.runs)]
        naive = [_child(CHILD_NAIVE, str(store)) for _ in range(3)]

        classify: list[float] = []
        onto = Ontology.open(home)
        try:
            for _ in range(2):
                t = time.perf_counter()
                ran = onto.classify()
                if not ran:
                    break
                classify.append(time.perf_counter() - t)
        finally:
            onto.close()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    n_classes = int(runs[0]["classes"])
    open_med = median([r["open"] for r in runs])
    total_med = median([r["total"] for r in runs])
    prior_med = median([r["prior_load"] for r in runs])
    imports_med = median([r["imports"] for r in runs])
    anc_med = median([r["all_ancestors"] for r in runs])
    naive_med = median([r["naive"] for r in naive])
    build_med = median(builds)
    classify_txt = (
        f"{median(classify):.2f} s (median of {len(classify)}; not run at load time)"
        if classify
        else "Java missing: not run"
    )
    body = f"""## Prior knowledge load (`prior_load`)

Warm start of the ontology store ({n_classes} classes, {size_mb:.1f} MB SQLite quadstore), each
run in a fresh subprocess, median of {len(runs)} runs after one warm-up run. Target: <= {TARGET_S:.0f} s.

| measure | median |
|---|---|
| `Ontology.open` (quadstore open + index read by SQL) | {open_med * 1000:.0f} ms |
| imports (`knowledge.prior`: owlready2, networkx, yaml) | {imports_med * 1000:.0f} ms |
| imports + `Ontology.open` | {total_med * 1000:.0f} ms |
| `PriorKnowledge.load` (ontology + object models) | {prior_med * 1000:.0f} ms |
| `ancestors()` of every class, first call (cold cache) | {anc_med * 1000:.0f} ms |
| naive: walk owlready2's entities (is_a, labels) | {naive_med * 1000:.0f} ms (median of {len(naive)}) |
| build from bddl's data (`Ontology.build`) | {build_med:.2f} s (median of {len(builds)}) |
| HermiT classification (`Ontology.classify`) | {classify_txt} |

Ratios in this run: imports + open is {total_med / TARGET_S:.2f}x the 1 s target; the SQL index
read is {naive_med / open_med:.1f}x faster than walking owlready2's entities.
"""
    print(body)
    if not args.no_write:
        write_section("prior_load", body, command="python -m bench.prior_load_bench")
    return 0 if total_med <= TARGET_S else 1


if __name__ == "__main__":
    raise SystemExit(main())
