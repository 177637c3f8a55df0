"""``taskexec memory show|export|query``: what the robot believes, in a form people can read."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from executive.cli_common import add_common_arguments, check_output_file, open_memory, positive_seconds
from executive.errors import UsageError

if TYPE_CHECKING:  # the memory pulls in owlready2 and SQLite: imported when a verb runs
    from knowledge.memory import RobotMemory

__all__ = ["memory_summary", "register"]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``memory`` with its sub-verbs ``show``, ``export`` and ``query``."""
    parser = subparsers.add_parser("memory", help="show, export or query the robot memory")
    verbs = parser.add_subparsers(dest="memory_command", metavar="VERB")
    verbs.required = True

    show = verbs.add_parser("show", help="what the robot believes: classes, instances, relations, places")
    add_common_arguments(show)
    show.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    show.add_argument("--all-classes", action="store_true", help="list every class with its ancestors")
    show.set_defaults(handler=_show)

    export = verbs.add_parser("export", help="the whole memory as RDF")
    add_common_arguments(export)
    export.add_argument("--format", choices=["turtle"], default="turtle")
    export.add_argument("--out", type=Path, default=None, help="write to this file instead of stdout")
    export.set_defaults(handler=_export)

    query = verbs.add_parser("query", help="run a SPARQL query over the exported memory")
    add_common_arguments(query)
    query.add_argument("sparql", help="a SPARQL SELECT query")
    query.add_argument("--json", action="store_true", help="print the rows as a JSON list")
    query.add_argument(
        "--timeout",
        type=positive_seconds,
        default=10.0,
        help="stop the query after this long [s] (default 10)",
    )
    query.add_argument(
        "--max-rows", type=int, default=10_000, metavar="N", help="refuse more result rows (default 10000)"
    )
    query.set_defaults(handler=_query)


def _round(values: Any, digits: int = 4) -> Any:
    return [round(float(v), digits) for v in values]


def memory_summary(memory: RobotMemory, all_classes: bool = False) -> dict[str, Any]:
    """The memory as plain data: the body of ``memory show --json``."""
    ontology = memory.prior.ontology
    snapshot = memory.working.snapshot()
    used = sorted(
        {o.class_name for o in snapshot.objects.values()}
        | {n.location_class for n in memory.prior.navigation.nodes()}
    )
    class_names = sorted(ontology.class_names()) if all_classes else used
    classes = {
        "count": len(ontology.class_names()),
        "listed": "all" if all_classes else "classes of instances and locations",
        "classes": [
            {
                "name": c,
                "synset": ontology.synset(c),
                "parents": list(ontology.parents(c)),
                "ancestors": list(ontology.ancestors(c)),
            }
            for c in class_names
        ],
    }
    instances = [
        {
            "name": o.name,
            "class": o.class_name,
            "position": _round(o.pose.position),
            "orientation": _round(o.pose.orientation),
            "covariance_trace": round(float(o.covariance.trace()), 6),
            "existence": round(o.existence, 4),
            "motion_model": o.motion_model.value,
            "attached_to": o.attached_to,
            "last_seen": o.last_seen,
            "hypothesis_source": o.hypothesis_source,
        }
        for o in sorted(snapshot.objects.values(), key=lambda o: o.name)
    ]
    agents = [
        {
            "name": a.name,
            "kind": a.kind,
            "position": _round(a.pose.position),
            "yaw": round(a.pose.yaw, 4),
            "hands": list(a.hands),
        }
        for a in sorted(snapshot.agents.values(), key=lambda a: a.name)
    ]
    relations = [
        {"predicate": r.predicate, "args": list(r.args), "value": r.value, "source": r.source, "time": r.time}
        for r in snapshot.relations
    ]
    nav = memory.prior.navigation
    navigation = {
        "nodes": [
            {
                "name": n.name,
                "type": n.node_type,
                "class": n.location_class,
                "pose": [n.x, n.y, n.yaw],
                "landmark": n.landmark,
                "part_of": n.parent_location,
            }
            for n in nav.nodes()
        ],
        "edges": [{"from": a, "to": b, "weight": round(w, 4)} for a, b, w in nav.edges()],
    }
    longterm = memory.longterm
    observations = longterm.observations()
    places = {}
    for class_name in sorted({o.class_name for o in observations}):
        places[class_name] = [
            {
                "location": p.location,
                "center": _round(p.center),
                "weight": round(p.weight, 4),
                "count": p.count,
            }
            for p in longterm.common_places(class_name, nav)
        ]
    return {
        "time": snapshot.time,
        "classes": classes,
        "instances": instances,
        "agents": agents,
        "relations": relations,
        "navigation": navigation,
        "longterm": {
            "observations": len(observations),
            "common_places": places,
            "operators": [
                {"name": op.name, "statechart": op.statechart, "trials": op.trials, "successes": op.successes}
                for op in longterm.operators()
            ],
            "experiments": len(longterm.experiments()),
        },
    }


def _print_text(summary: dict[str, Any]) -> None:
    out = sys.stdout.write
    out(f"memory at t = {summary['time']:.1f} s; {summary['classes']['count']} classes in the ontology\n\n")
    out("instances:\n")
    for o in summary["instances"]:
        x, y, z = o["position"]
        hyp = f"  hypothesis from {o['hypothesis_source']}" if o["hypothesis_source"] else ""
        out(
            f"  {o['name']:<12} {o['class']:<24} at ({x:6.2f}, {y:6.2f}, {z:5.2f})  "
            f"tr(cov) {o['covariance_trace']:.4f} m²  existence {o['existence']:.2f}{hyp}\n"
        )
    out("agents:\n")
    for a in summary["agents"]:
        x, y, _ = a["position"]
        out(
            f"  {a['name']:<12} {a['kind']:<6} at ({x:6.2f}, {y:6.2f}) yaw {a['yaw']:5.2f}  "
            f"hands {', '.join(a['hands'])}\n"
        )
    out("relations:\n")
    for r in summary["relations"]:
        sign = "" if r["value"] else "not "
        out(
            f"  {sign}({r['predicate']} {' '.join(r['args'])})   told by {r['source']} at {r['time']:.1f} s\n"
        )
    out("classes of what memory holds (nearest ancestor first):\n")
    for c in summary["classes"]["classes"]:
        out(
            f"  {c['name']:<24} < {' < '.join(c['ancestors'][:6])}"
            f"{' ...' if len(c['ancestors']) > 6 else ''}\n"
        )
    out("navigation graph:\n")
    for n in summary["navigation"]["nodes"]:
        extra = f" (reached from {n['landmark']})" if n["type"] == "placement" else ""
        out(f"  {n['name']:<16} {n['type']:<9} {n['class']}{extra}\n")
    for e in summary["navigation"]["edges"]:
        out(f"  {e['from']} -- {e['to']}  {e['weight']:.2f} m\n")
    lt = summary["longterm"]
    out(f"long-term memory: {lt['observations']} observations, {lt['experiments']} experiments\n")
    for class_name, places in lt["common_places"].items():
        text = ", ".join(f"{p['location']} ({p['weight']:.0%})" for p in places)
        out(f"  common places of {class_name}: {text}\n")
    for op in lt["operators"]:
        out(
            f"  operator {op['name']:<9} -> {op['statechart']:<22} "
            f"{op['successes']}/{op['trials']} succeeded\n"
        )


def _show(args: argparse.Namespace) -> int:
    with open_memory(args, reading=True) as memory:
        summary = memory_summary(memory, all_classes=args.all_classes)
    if args.json:
        json.dump(summary, sys.stdout)
        sys.stdout.write("\n")
    else:
        _print_text(summary)
    return 0


def _export(args: argparse.Namespace) -> int:
    from knowledge.rdf import export_turtle

    if args.out is not None:
        check_output_file(args.out)
    with open_memory(args, reading=True) as memory:
        text = export_turtle(memory)
    if args.out is not None:
        args.out.write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 0


def _query(args: argparse.Namespace) -> int:
    from knowledge.rdf import query

    if args.max_rows < 1:
        raise UsageError(f"--max-rows must be at least 1, got {args.max_rows}")
    with open_memory(args, reading=True) as memory:
        rows = query(memory, args.sparql, timeout=args.timeout, max_rows=args.max_rows)
    if args.json:
        json.dump(rows, sys.stdout)
        sys.stdout.write("\n")
    else:
        for row in rows:
            sys.stdout.write("  ".join(f"{k}={v}" for k, v in row.items()) + "\n")
    return 0
