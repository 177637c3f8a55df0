"""``taskexec statechart list`` and ``taskexec statechart render NAME --format svg|dot|mermaid``."""

from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import Any

from executive.cli_common import add_common_arguments, check_output_file

__all__ = ["register"]

logger = logging.getLogger(__name__)

#: skills.statechart.render's formats, spelled out so that building the parser imports no
#: statechart code (tests/executive/test_cli_startup.py checks that the two agree)
FORMATS = ("dot", "svg", "mermaid")


def register(subparsers: Any) -> None:
    """Add the ``statechart`` verb and its ``list`` and ``render`` subcommands."""
    parser = subparsers.add_parser("statechart", help="list and render the statecharts taskexec ships")
    sub = parser.add_subparsers(dest="statechart_command", metavar="SUBCOMMAND")
    sub.required = True
    p_list = sub.add_parser("list", help="every chart the project ships")
    add_common_arguments(p_list)
    p_list.set_defaults(handler=_list)
    p_render = sub.add_parser("render", help="export a chart as Graphviz DOT, SVG or Mermaid")
    add_common_arguments(p_render)
    p_render.add_argument(
        "name", metavar="NAME", help="chart name (see 'taskexec statechart list') or a chart file"
    )
    p_render.add_argument("--format", choices=FORMATS, default="dot", help="output format (default: dot)")
    p_render.add_argument(
        "--out", type=Path, default=None, metavar="FILE", help="write here instead of stdout"
    )
    p_render.set_defaults(handler=_render)


def _list(args: argparse.Namespace) -> int:
    from skills.charts import default_registry

    reg = default_registry()
    for name in reg.names():
        chart = reg.load(name)
        desc = chart.description or chart.root_state.description
        print(f"{name}\t{reg.path(name).name}\t{desc}")
    return 0


def _render(args: argparse.Namespace) -> int:
    from skills.charts import default_registry
    from skills.statechart.io import load_chart
    from skills.statechart.render import render as render_chart
    from skills.statechart.render import to_svg

    if args.out is not None:
        check_output_file(args.out)
    reg = default_registry()
    candidate = Path(args.name)
    if (
        args.name not in reg.names()
        and candidate.suffix in (".yaml", ".yml", ".json")
        and candidate.is_file()
    ):
        chart = load_chart(candidate)
    else:
        chart = reg.load(args.name)
    if args.format == "svg":
        text, is_svg = to_svg(chart)
        if not is_svg:  # DOT text in a .svg file, with status 0, was a broken picture
            print(
                "taskexec statechart render: error: SVG needs Graphviz's dot program (Debian package "
                "graphviz), which did not run; nothing was written (--format dot or mermaid need none)",
                file=sys.stderr,
            )
            return 1
    else:
        text = render_chart(chart, args.format)
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text, encoding="utf-8")
    else:
        sys.stdout.write(text)
    return 0
