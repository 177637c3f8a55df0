"""Render a chart (and optionally a live configuration) as Graphviz DOT, SVG or Mermaid.

One renderer serves the spec and a snapshot: pass the active paths to highlight them.
SVG goes through the ``graphviz`` Python package (and its ``dot`` program) when both are
installed; otherwise :func:`render` with ``format="svg"`` returns the DOT text and says so
in the log, so the command still works on a bare machine.
"""

from __future__ import annotations

import logging
import shutil
import subprocess
from collections.abc import Iterable

from skills.statechart.errors import UnknownName
from skills.statechart.model import ChartSpec, StateSpec, SubstateKind

__all__ = ["FORMATS", "render", "to_dot", "to_mermaid", "to_svg"]

logger = logging.getLogger(__name__)

FORMATS = ("dot", "svg", "mermaid")


def _q(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _nid(path: str) -> str:
    return "n_" + "".join(c if c.isalnum() else "_" for c in path)


def to_dot(chart: ChartSpec, active: Iterable[str] = ()) -> str:
    """Graphviz DOT: compound states as clusters, end states as double circles, remote
    states dashed; states whose path is in ``active`` are filled."""
    active_set = set(active)
    lines = [
        f"digraph {_q(chart.name)} {{",
        "  compound=true; rankdir=LR; node [shape=box, style=rounded, fontname=Helvetica];",
        "  edge [fontname=Helvetica, fontsize=10];",
    ]

    def state_block(spec: StateSpec, path: str, indent: str, depth: int) -> None:
        init_id = _nid(path + "/__init")
        if spec.substates:
            lines.append(f'{indent}{init_id} [shape=point, width=0.12, label=""];')
        for sub in spec.substates:
            p = f"{path}/{sub.name}"
            nid = _nid(p)
            fill = ', style="rounded,filled", fillcolor="#ffe08a"' if p in active_set else ""
            tpl = chart.states.get(sub.state) if sub.state else None
            if sub.kind is SubstateKind.END:
                lines.append(f"{indent}{nid} [shape=doublecircle, label={_q(sub.name)}{fill}];")
            elif sub.kind is SubstateKind.LOCAL and tpl is not None and tpl.substates and depth < 16:
                lines.append(f"{indent}subgraph cluster_{nid} {{")
                style = 'style="rounded,filled"; fillcolor="#fff4cc"' if p in active_set else "style=rounded"
                label = sub.name if sub.state == sub.name else f"{sub.name} : {sub.state}"
                lines.append(f"{indent}  label={_q(label)}; {style};")
                lines.append(f'{indent}  {nid} [shape=point, style=invis, width=0.01, label=""];')
                state_block(tpl, p, indent + "  ", depth + 1)
                lines.append(f"{indent}}}")
            elif sub.kind in (SubstateKind.REMOTE, SubstateKind.DYNAMIC_REMOTE):
                what = sub.state if sub.kind is SubstateKind.REMOTE else f"${sub.state_input}"
                label = f"{sub.name}\\n⇢ {sub.group or 'local'}.{what}"
                dashed = '"rounded,dashed,filled"' if p in active_set else '"rounded,dashed"'
                color = ', fillcolor="#ffe08a"' if p in active_set else ""
                lines.append(f'{indent}{nid} [label="{label}", style={dashed}, color="#2e7d32"{color}];')
            else:
                label = sub.name if (sub.state in (None, sub.name)) else f"{sub.name} : {sub.state}"
                lines.append(f"{indent}{nid} [label={_q(label)}{fill}];")
        if spec.initial is not None:
            lines.append(
                f"{indent}{init_id} -> {_nid(path + '/' + spec.initial.target)}"
                f"{_lhead(chart, spec, spec.initial.target, path)};"
            )
        for t in spec.transitions:
            src, dst = f"{path}/{t.source}", f"{path}/{t.target}"
            attrs = [f"label={_q(t.label())}"]
            attrs += _cluster_attrs(chart, spec, t.source, src, "ltail")
            attrs += _cluster_attrs(chart, spec, t.target, dst, "lhead")
            lines.append(f"{indent}{_nid(src)} -> {_nid(dst)} [{', '.join(attrs)}];")

    root = chart.root_state
    lines.append(f"  subgraph cluster_{_nid(chart.root)} {{")
    lines.append(f"    label={_q(chart.root)}; style=rounded;")
    state_block(root, chart.root, "    ", 0)
    lines.append("  }")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _is_cluster(chart: ChartSpec, parent: StateSpec, name: str) -> bool:
    sub = parent.substate_map.get(name)
    if sub is None or sub.kind is not SubstateKind.LOCAL or not sub.state:
        return False
    tpl = chart.states.get(sub.state)
    return bool(tpl and tpl.substates)


def _cluster_attrs(chart: ChartSpec, parent: StateSpec, name: str, path: str, attr: str) -> list[str]:
    return [f"{attr}=cluster_{_nid(path)}"] if _is_cluster(chart, parent, name) else []


def _lhead(chart: ChartSpec, parent: StateSpec, name: str, path: str) -> str:
    attrs = _cluster_attrs(chart, parent, name, f"{path}/{name}", "lhead")
    return f" [{attrs[0]}]" if attrs else ""


def _mid(path: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in path)


def to_mermaid(chart: ChartSpec, active: Iterable[str] = ()) -> str:
    """Mermaid ``stateDiagram-v2`` text; active states get the ``active`` class."""
    active_set = set(active)
    out = ["stateDiagram-v2", "  classDef active fill:#ffe08a,stroke:#b58900"]
    actives: list[str] = []

    def block(spec: StateSpec, path: str, indent: str, depth: int) -> None:
        for sub in spec.substates:
            p = f"{path}/{sub.name}"
            mid = _mid(p)
            tpl = chart.states.get(sub.state) if sub.state else None
            if p in active_set:
                actives.append(mid)
            if sub.kind is SubstateKind.END:
                out.append(f'{indent}state "{sub.name}" as {mid}')
                out.append(f"{indent}{mid} --> [*]")
            elif sub.kind is SubstateKind.LOCAL and tpl is not None and tpl.substates and depth < 16:
                out.append(f'{indent}state "{sub.name}" as {mid}')
                out.append(f"{indent}state {mid} {{")
                block(tpl, p, indent + "  ", depth + 1)
                out.append(f"{indent}}}")
            elif sub.kind is SubstateKind.REMOTE:
                out.append(f'{indent}state "{sub.name} (remote {sub.group}.{sub.state})" as {mid}')
            elif sub.kind is SubstateKind.DYNAMIC_REMOTE:
                out.append(f'{indent}state "{sub.name} (dynamic ${sub.state_input})" as {mid}')
            else:
                out.append(f'{indent}state "{sub.name}" as {mid}')
        if spec.initial is not None:
            out.append(f"{indent}[*] --> {_mid(path + '/' + spec.initial.target)}")
        for t in spec.transitions:
            label = t.label().replace(":", "∶")
            out.append(f"{indent}{_mid(path + '/' + t.source)} --> {_mid(path + '/' + t.target)} : {label}")

    root_id = _mid(chart.root)
    out.append(f'  state "{chart.root}" as {root_id}')
    out.append(f"  state {root_id} {{")
    block(chart.root_state, chart.root, "    ", 0)
    out.append("  }")
    out.append(f"  [*] --> {root_id}")
    for a in actives:
        out.append(f"  class {a} active")
    return "\n".join(out) + "\n"


def to_svg(chart: ChartSpec, active: Iterable[str] = ()) -> tuple[str, bool]:
    """``(text, is_svg)``: SVG laid out by Graphviz's ``dot`` program, or the DOT text when
    ``dot`` is not installed (Debian package ``graphviz``)."""
    dot = to_dot(chart, active)
    program = shutil.which("dot")
    if program is None:
        logger.warning("Graphviz's dot program is not installed; writing DOT text instead of SVG")
        return dot, False
    try:
        done = subprocess.run(
            [program, "-Tsvg"], input=dot, capture_output=True, text=True, timeout=60, check=False
        )
    except (OSError, subprocess.TimeoutExpired) as exc:
        logger.warning("dot could not render SVG (%s); writing DOT text instead", exc)
        return dot, False
    if done.returncode != 0:
        logger.warning("dot failed (%s); writing DOT text instead", done.stderr.strip())
        return dot, False
    return done.stdout, True


def render(chart: ChartSpec, fmt: str, active: Iterable[str] = ()) -> str:
    """The chart in ``fmt`` (one of :data:`FORMATS`)."""
    if fmt == "dot":
        return to_dot(chart, active)
    if fmt == "mermaid":
        return to_mermaid(chart, active)
    if fmt == "svg":
        return to_svg(chart, active)[0]
    raise UnknownName(fmt, "render format", FORMATS)
