"""Load scenario files in stages: parse YAML, merge ``extends``, check the schema, build, check references.

Every stage raises :class:`~knowledge.errors.ScenarioError` naming the file, the line and
the field, so a person editing a scenario by hand is pointed at the mistake. YAML is read
with the safe loader only; nothing in a scenario is ever evaluated.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Iterable, Mapping
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from knowledge.errors import ScenarioError, close_matches
from knowledge.scenario.consistency import check_world
from knowledge.scenario.model import (
    AgentSpec,
    BeliefObject,
    BeliefSpec,
    DoorSpec,
    FurnitureSpec,
    LocationSpec,
    ObjectSpec,
    ObservationSpec,
    RelationSpec,
    Scenario,
    Source,
    SurfaceSpec,
    WorldSpec,
)
from knowledge.textfile import TextFileError, load_yaml_bounded, read_user_text

__all__ = ["load_scenario", "load_scenario_text", "scenario_path", "shipped_scenarios"]

logger = logging.getLogger(__name__)

_MAX_EXTENDS_DEPTH = 8


class _Sourced(dict[str, Any]):
    """A YAML mapping that remembers the file and line of itself and of each key."""

    file: str = "<scenario>"
    line: int | None = None
    key_lines: dict[str, int]


class _SourcedList(list[Any]):
    file: str = "<scenario>"
    line: int | None = None


def _make_loader(file: str) -> type[yaml.SafeLoader]:
    class Loader(yaml.SafeLoader):
        pass

    def construct_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode) -> _Sourced:
        loader.flatten_mapping(node)
        out = _Sourced()
        out.file, out.line, out.key_lines = file, node.start_mark.line + 1, {}
        for key_node, value_node in node.value:
            # Keys are read as text, so YAML 1.1's booleans ("on", "yes") stay field names.
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
            if not isinstance(key, str):
                raise ScenarioError(
                    file, f"mapping keys must be text, got {key!r}", line=key_node.start_mark.line + 1
                )
            if key in out:
                raise ScenarioError(file, f"duplicate key {key!r}", line=key_node.start_mark.line + 1)
            out[key] = loader.construct_object(value_node, deep=True)
            out.key_lines[key] = key_node.start_mark.line + 1
        return out

    def construct_sequence(loader: yaml.SafeLoader, node: yaml.SequenceNode) -> _SourcedList:
        out = _SourcedList(loader.construct_object(child, deep=True) for child in node.value)
        out.file, out.line = file, node.start_mark.line + 1
        return out

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, construct_mapping)
    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, construct_sequence)
    return Loader


def _parse(text: str, file: str) -> _Sourced:
    try:
        data, problem = load_yaml_bounded(_make_loader(file)(text))
        if problem is not None:
            raise ScenarioError(file, problem)
    except yaml.MarkedYAMLError as exc:
        line = exc.problem_mark.line + 1 if exc.problem_mark is not None else None
        raise ScenarioError(file, f"not valid YAML: {exc.problem}", line=line) from None
    except yaml.YAMLError as exc:
        raise ScenarioError(file, f"not valid YAML: {exc}") from None
    except RecursionError:
        raise ScenarioError(file, "nested too deeply to read") from None
    if not isinstance(data, _Sourced):
        raise ScenarioError(file, "a scenario file must be a mapping with at least a 'scenario' key")
    return data


# --- where things are -------------------------------------------------------------------


def _scenarios_dir() -> Path:
    return Path(str(resources.files("knowledge") / "scenarios"))


def shipped_scenarios() -> tuple[str, ...]:
    """Names of the scenarios that ship with taskexec."""
    return tuple(sorted(p.stem for p in _scenarios_dir().glob("*.yaml")))


def scenario_path(name_or_path: str | Path, relative_to: Path | None = None) -> Path:
    """Resolve a shipped scenario name or a file path; raises ScenarioError when neither exists."""
    text = str(name_or_path)
    candidate = Path(text)
    if relative_to is not None and not candidate.is_absolute():
        relative_candidate = relative_to / candidate
        if relative_candidate.is_file():
            return relative_candidate
    if candidate.suffix in (".yaml", ".yml") or "/" in text:
        if candidate.is_file():
            return candidate
        if candidate.is_dir():
            raise ScenarioError(
                text, "is a directory; give a scenario YAML file or a shipped scenario's name"
            )
        raise ScenarioError(text, "no such scenario file")
    shipped = _scenarios_dir() / f"{text}.yaml"
    if shipped.is_file():
        return shipped
    names = shipped_scenarios()
    hint = close_matches(text, names)
    raise ScenarioError(
        text,
        f"no shipped scenario of that name (shipped: {', '.join(names)})"
        + (f"; did you mean {hint[0]!r}?" if hint else "")
        + "; or give a path to a .yaml file",
    )


# --- merging variants ----------------------------------------------------------------------

_NAMED_LISTS = {
    ("world", "furniture"),
    ("world", "doors"),
    ("world", "locations"),
    ("world", "agents"),
    ("world", "objects"),
    ("beliefs", "objects"),
}


def _merge(base: Any, over: Any, path: tuple[str, ...]) -> Any:
    """Merge ``over`` onto ``base``: mappings key by key, named lists entry by entry."""
    if isinstance(base, dict) and isinstance(over, dict):
        merged = _Sourced(base)
        merged.file = getattr(over, "file", getattr(base, "file", "<scenario>"))
        merged.line = getattr(over, "line", None)
        merged.key_lines = {**getattr(base, "key_lines", {}), **getattr(over, "key_lines", {})}
        for key, value in over.items():
            merged[key] = _merge(base[key], value, (*path, key)) if key in base else value
        return merged
    if path in _NAMED_LISTS and isinstance(base, list) and isinstance(over, list):
        merged_list = _SourcedList(base)
        index = {e.get("name"): i for i, e in enumerate(merged_list) if isinstance(e, dict)}
        for entry in over:
            name = entry.get("name") if isinstance(entry, dict) else None
            if name in index:
                merged_list[index[name]] = _merge(merged_list[index[name]], entry, (*path, "*"))
            else:
                merged_list.append(entry)
        return merged_list
    return over


def _apply_removals(data: _Sourced, file: str) -> None:
    removal = data.pop("remove", None) or {}
    targets = {
        "objects": (("world", "objects"), "name"),
        "beliefs": (("beliefs", "objects"), "name"),
        "observations": (("beliefs", "observations"), "instance"),
    }
    for what, names in removal.items():
        (section, key), field = targets[what]
        entries = data.get(section, {}).get(key, [])
        known = {e.get(field) for e in entries if isinstance(e, dict)}
        for name in names:
            if name not in known:
                raise ScenarioError(
                    file,
                    f"remove.{what}: {name!r} is not in the base scenario",
                    line=getattr(removal, "line", None),
                )
        kept = _SourcedList(e for e in entries if not (isinstance(e, dict) and e.get(field) in set(names)))
        if what == "objects":
            _keep_beliefs_of_removed(
                data, [e for e in entries if isinstance(e, dict) and e.get("name") in set(names)]
            )
        if section in data and key in data[section]:
            data[section][key] = kept


def _keep_beliefs_of_removed(data: _Sourced, removed: list[Any]) -> None:
    """A removed object's beliefs keep what the robot saw: class, support and place of the base."""
    beliefs = data.get("beliefs", {}).get("objects", [])
    by_name = {e["name"]: e for e in removed}
    for belief in beliefs:
        world_entry = by_name.get(belief.get("name")) if isinstance(belief, dict) else None
        if world_entry is not None:
            for key in ("class", "on", "xy", "yaw"):
                if key in world_entry and key not in belief:
                    belief[key] = world_entry[key]


def _resolve(path: Path, depth: int = 0) -> _Sourced:
    file = str(path)
    try:
        text = read_user_text(path)
    except TextFileError as exc:
        raise ScenarioError(file, exc.reason) from None
    data = _parse(text, file)
    base_name = data.pop("extends", None)
    if base_name is None:
        if "remove" in data:
            raise ScenarioError(
                file,
                "'remove' needs 'extends' (it removes entries of the base scenario)",
                line=data.key_lines.get("remove"),
            )
        return data
    if depth >= _MAX_EXTENDS_DEPTH:
        raise ScenarioError(
            file,
            f"'extends' nests deeper than {_MAX_EXTENDS_DEPTH} levels (a cycle?)",
            line=data.key_lines.get("extends"),
        )
    if not isinstance(base_name, str):
        raise ScenarioError(file, "'extends' must name a scenario", line=data.key_lines.get("extends"))
    base = _resolve(scenario_path(base_name, relative_to=path.parent), depth + 1)
    removal = data.pop("remove", None)
    merged = _merge(base, data, ())
    assert isinstance(merged, _Sourced)
    if removal is not None:
        merged["remove"] = removal
        _apply_removals(merged, file)
    return merged


# --- schema -----------------------------------------------------------------------------


@cache
def _validator() -> jsonschema.Draft202012Validator:
    schema = json.loads(
        (resources.files("knowledge.scenario") / "scenario.schema.json").read_text(encoding="utf-8")
    )
    return jsonschema.Draft202012Validator(schema)


def _locate(data: Any, path: Iterable[Any]) -> Source:
    """The file and line of the deepest sourced node on ``path``."""
    node, file, line = data, getattr(data, "file", "<scenario>"), getattr(data, "line", None)
    for step in path:
        if isinstance(node, dict) and step in node:
            line = node.key_lines.get(step, line) if isinstance(node, _Sourced) else line
            node = node[step]
        elif isinstance(node, list) and isinstance(step, int) and step < len(node):
            node = node[step]
        else:
            break
        file = getattr(node, "file", file)
        line = getattr(node, "line", None) or line
    return Source(file, line)


def _field_path(path: Iterable[Any]) -> str:
    out = ""
    for step in path:
        out += f"[{step}]" if isinstance(step, int) else (f".{step}" if out else str(step))
    return out or "(top level)"


def _check_schema(data: _Sourced) -> None:
    errors = sorted(_validator().iter_errors(data), key=lambda e: (len(e.absolute_path), e.message))
    if not errors:
        return
    err = errors[0]
    where = _locate(data, err.absolute_path)
    message = err.message
    if err.validator == "additionalProperties":
        allowed = sorted(err.schema.get("properties", {}))
        message += f" (allowed: {', '.join(allowed)})"
    elif err.validator == "pattern":
        message = (
            f"{err.instance!r} is not a valid name (lower case letters, digits and _, starting with a letter)"
        )
    raise ScenarioError(where.file, message, line=where.line, field=_field_path(err.absolute_path))


# --- building -----------------------------------------------------------------------------


def _src(entry: Any) -> Source:
    return Source(getattr(entry, "file", "<scenario>"), getattr(entry, "line", None))


def _fail(entry: Any, field: str, message: str) -> ScenarioError:
    src = _src(entry)
    return ScenarioError(src.file, message, line=src.line, field=field)


def _pair(entry: Any, field: str, values: Iterable[float]) -> tuple[float, float]:
    a, b = _finite(entry, field, values)
    return (a, b)


def _triple(entry: Any, field: str, values: Iterable[float]) -> tuple[float, float, float]:
    a, b, c = _finite(entry, field, values)
    return (a, b, c)


def _finite(entry: Any, field: str, values: Iterable[float]) -> tuple[float, ...]:
    out = tuple(float(v) for v in values)
    if not all(math.isfinite(v) for v in out):
        raise _fail(entry, field, f"{list(out)} contains NaN or infinity")
    return out


def _unique(entries: Iterable[Any], kind: str, field: str) -> dict[str, Any]:
    seen: dict[str, Any] = {}
    for entry in entries:
        name = entry["name"]
        if name in seen:
            raise _fail(
                entry, field, f"duplicate {kind} name {name!r} (first at line {_src(seen[name]).line})"
            )
        seen[name] = entry
    return seen


def _ref(entry: Any, field: str, name: str, known: Mapping[str, Any], kind: str) -> None:
    if name not in known:
        hint = close_matches(name, known)
        raise _fail(
            entry,
            field,
            f"unknown {kind} {name!r}"
            + (f"; did you mean {hint[0]!r}?" if hint else "")
            + f" (known: {', '.join(sorted(known))})",
        )


def _build_world(raw: Mapping[str, Any]) -> WorldSpec:
    furniture_raw = _unique(raw.get("furniture", []), "furniture", "world.furniture")
    doors_raw = _unique(raw.get("doors", []), "door", "world.doors")
    locations_raw = _unique(raw.get("locations", []), "location", "world.locations")
    agents_raw = _unique(raw.get("agents", []), "agent", "world.agents")
    objects_raw = _unique(raw.get("objects", []), "object", "world.objects")

    furniture = tuple(
        FurnitureSpec(
            name=e["name"],
            class_name=e["class"],
            position=_pair(e, "position", e["position"]),
            yaw=float(e.get("yaw", 0.0)),
            size=_triple(e, "size", e["size"]),
            movable=bool(e.get("movable", False)),
            source=_src(e),
        )
        for e in furniture_raw.values()
    )
    doors = []
    for e in doors_raw.values():
        _ref(e, "of", e["of"], furniture_raw, "furniture")
        doors.append(
            DoorSpec(
                e["name"],
                e["of"],
                e.get("side", "front"),
                e.get("hinge", "left"),
                bool(e.get("open", False)),
                _src(e),
            )
        )

    locations = []
    for e in locations_raw.values():
        surface = None
        if "surface" in e:
            s = e["surface"]
            surface = SurfaceSpec(
                _pair(s, "surface.center", s["center"]),
                _pair(s, "surface.size", s["size"]),
                float(s["height"]),
            )
        if "stand_at" not in e and "reached_from" not in e:
            raise _fail(
                e,
                "world.locations",
                f"location {e['name']!r} needs 'stand_at' (a landmark) or "
                "'reached_from' (the landmark to stand at)",
            )
        for key, kind, known in (
            ("reached_from", "location", locations_raw),
            ("part_of", "location", locations_raw),
            ("behind", "door", doors_raw),
        ):
            if key in e:
                _ref(e, key, e[key], known, kind)
        if "reached_from" in e and "stand_at" not in locations_raw[e["reached_from"]]:
            raise _fail(e, "reached_from", f"{e['reached_from']!r} is not a landmark (it has no 'stand_at')")
        locations.append(
            LocationSpec(
                name=e["name"],
                class_name=e["class"],
                stand_at=_triple(e, "stand_at", e["stand_at"]) if "stand_at" in e else None,
                surface=surface,
                reached_from=e.get("reached_from"),
                part_of=e.get("part_of"),
                behind=e.get("behind"),
                source=_src(e),
            )
        )

    landmarks = {n: e for n, e in locations_raw.items() if "stand_at" in e}
    paths = []
    for p in raw.get("paths", []):
        for end in p[:2]:
            _ref(p, "world.paths", end, landmarks, "landmark")
        paths.append((p[0], p[1], float(p[2]) if len(p) > 2 else None))

    agents = []
    for e in agents_raw.values():
        if "at" in e:
            _ref(e, "at", e["at"], locations_raw, "location")
        if "at" not in e and "pose" not in e:
            raise _fail(e, "world.agents", f"agent {e['name']!r} needs 'at' (a location) or 'pose'")
        agents.append(
            AgentSpec(
                name=e["name"],
                kind=e["kind"],
                at=e.get("at"),
                pose=_triple(e, "pose", e["pose"]) if "pose" in e else None,
                hands=tuple(e.get("hands", [])),
                knows=dict(e.get("knows", {})),
                source=_src(e),
            )
        )
    robots = [a for a in agents if a.kind == "robot"]
    if len(robots) > 1:
        raise ScenarioError(
            _src(raw).file,
            f"only one robot is supported, got {[r.name for r in robots]}",
            line=_src(raw).line,
            field="world.agents",
        )
    hands: dict[str, str] = {}
    for a in agents:
        for h in a.hands:
            if h in hands:
                raise _fail(agents_raw[a.name], "hands", f"hand {h!r} already belongs to {hands[h]!r}")
            hands[h] = a.name

    surfaces = {n: e for n, e in locations_raw.items() if "surface" in e}
    objects = []
    for e in objects_raw.values():
        if e["name"] in locations_raw or e["name"] in agents_raw or e["name"] in hands:
            raise _fail(e, "name", f"object name {e['name']!r} is already used by a location, agent or hand")
        _ref(e, "on", e["on"], surfaces, "placement location")
        xy = _pair(e, "xy", e["xy"])
        loc = next(x for x in locations if x.name == e["on"])
        assert loc.surface is not None
        if not loc.surface.contains_xy(*xy):
            raise _fail(
                e,
                "xy",
                f"{list(xy)} is not on the surface of {e['on']!r} "
                f"(centre {list(loc.surface.center)}, size {list(loc.surface.size)})",
            )
        objects.append(
            ObjectSpec(
                e["name"],
                e["class"],
                e["on"],
                xy,
                float(e.get("yaw", 0.0)),
                int(e.get("particles", 0)),
                _src(e),
                _rgba(e["particle_rgba"]) if "particle_rgba" in e else None,
            )
        )
    return WorldSpec(
        tuple(furniture), tuple(doors), tuple(locations), tuple(paths), tuple(agents), tuple(objects)
    )


def _rgba(values: Any) -> tuple[float, float, float, float]:
    r, g, b, a = (float(v) for v in values)  # the schema checked four numbers in 0..1
    return r, g, b, a


def _build_beliefs(raw: Mapping[str, Any], world: WorldSpec) -> BeliefSpec:
    locations = {loc.name: loc for loc in world.locations}
    surfaces = {n: loc for n, loc in locations.items() if loc.surface is not None}
    landmarks = {n: loc for n, loc in locations.items() if loc.is_landmark}
    world_objects = {o.name: o for o in world.objects}
    defaults = raw.get("default", {})
    entries = _unique(raw.get("objects", []), "believed object", "beliefs.objects")
    objects = []
    for e in entries.values():
        known = world_objects.get(e["name"])
        if known is None and not {"class", "on", "xy"} <= set(e):
            raise _fail(
                e,
                "beliefs.objects",
                f"{e['name']!r} is not in the world, so its belief needs 'class', 'on' and 'xy'",
            )
        on = e.get("on", known.on if known else None)
        _ref(e, "on", on, surfaces, "placement location")
        objects.append(
            BeliefObject(
                name=e["name"],
                class_name=e.get("class", known.class_name if known else ""),
                on=on,
                xy=_pair(e, "xy", e["xy"]) if "xy" in e else known.xy,  # type: ignore[union-attr]
                yaw=float(e.get("yaw", known.yaw if known else 0.0)),
                seen_ago=float(e.get("seen_ago", defaults.get("seen_ago", 0.0))),
                sigma=float(e.get("sigma", defaults.get("sigma", 0.02))),
                existence=float(e.get("existence", defaults.get("existence", 1.0))),
                source=_src(e),
                class_source=_src(e) if "class" in e or known is None else known.source,
            )
        )
    robot_at = raw.get("robot", {}).get("at")
    if robot_at is not None:
        _ref(raw["robot"], "beliefs.robot.at", robot_at, landmarks, "landmark")
    doors = dict(raw.get("doors", {}))
    door_names = {d.name: d for d in world.doors}
    for name in doors:
        _ref(raw["doors"], "beliefs.doors", name, door_names, "door")
    observations = []
    for e in raw.get("observations", []):
        _ref(e, "on", e["on"], surfaces, "placement location")
        observations.append(
            ObservationSpec(
                e["class"],
                e["instance"],
                e["on"],
                _pair(e, "xy", e["xy"]),
                float(e["at"]),
                _src(e),
            )
        )
    relations = tuple(
        RelationSpec(r["predicate"], tuple(r["args"]), bool(r.get("value", True)), _src(r))
        for r in raw.get("relations", [])
    )
    return BeliefSpec(
        float(raw.get("time", 0.0)), robot_at, doors, tuple(objects), relations, tuple(observations)
    )


def _build(data: _Sourced, file: str) -> Scenario:
    _check_schema(data)
    world = _build_world(data.get("world", {}))
    check_world(world, file)
    beliefs = _build_beliefs(data.get("beliefs", {}), world)
    return Scenario(data["scenario"], str(data.get("description", "")).strip(), file, world, beliefs)


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a shipped scenario by name (``"dinner"``) or a scenario file by path.

    Raises:
        ScenarioError: the file is missing, is not YAML, breaks the schema, or refers to
            something it does not define; the message names the file, line and field.
    """
    path = scenario_path(name_or_path)
    data = _resolve(path)
    scenario = _build(data, str(path))
    logger.info(
        "loaded scenario %r from %s: %d objects, %d locations",
        scenario.name,
        path,
        len(scenario.world.objects),
        len(scenario.world.locations),
    )
    return scenario


def load_scenario_text(text: str, file: str = "<scenario>") -> Scenario:
    """Load a scenario from YAML text (``extends`` is resolved against the shipped scenarios)."""
    data = _parse(text, file)
    base_name = data.pop("extends", None)
    if base_name is not None:
        removal = data.pop("remove", None)
        base = _resolve(scenario_path(str(base_name)))
        merged = _merge(base, data, ())
        assert isinstance(merged, _Sourced)
        if removal is not None:
            merged["remove"] = removal
            _apply_removals(merged, file)
        data = merged
    elif "remove" in data:
        raise ScenarioError(file, "'remove' needs 'extends'", line=data.key_lines.get("remove"))
    return _build(data, file)
