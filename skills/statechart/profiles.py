"""Profiles: a tree of parameter sets (root -> robot -> variant) that supply defaults.

A default resolves from the selected profile up to the root, and falls back to the
default the chart declares. Profiles also carry group configuration values (service
names and the like), merged the same way.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from skills.statechart.errors import ProfileError, UnknownName

__all__ = ["ROOT_PROFILE", "Profile", "ProfileTree"]

ROOT_PROFILE = "root"

_MISSING = object()


@dataclass(frozen=True)
class Profile:
    """One parameter set.

    Attributes:
        defaults: ``{state template: {parameter key: value}}``.
        config: group configuration values.
    """

    name: str
    parent: str | None = None
    defaults: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    config: Mapping[str, Any] = field(default_factory=dict)


class ProfileTree:
    """Profiles by name, with exactly one root (the profile without a parent)."""

    def __init__(self, profiles: Iterable[Profile] = ()) -> None:
        self._profiles: dict[str, Profile] = {}
        for p in profiles:
            if p.name in self._profiles:
                raise ProfileError(f"profile {p.name!r} is defined twice")
            self._profiles[p.name] = p
        if not self._profiles:
            self._profiles[ROOT_PROFILE] = Profile(ROOT_PROFILE)
        roots = [p.name for p in self._profiles.values() if p.parent is None]
        if len(roots) != 1:
            raise ProfileError(
                f"a profile tree needs exactly one root (a profile without parent), found {roots}"
            )
        for p in self._profiles.values():
            self.chain(p.name)

    @property
    def root(self) -> str:
        return next(p.name for p in self._profiles.values() if p.parent is None)

    def names(self) -> tuple[str, ...]:
        return tuple(self._profiles)

    def get(self, name: str) -> Profile:
        try:
            return self._profiles[name]
        except KeyError:
            raise UnknownName(name, "profile", self._profiles) from None

    def chain(self, name: str) -> tuple[Profile, ...]:
        """The selected profile and its ancestors, most specific first."""
        out: list[Profile] = []
        current: str | None = name
        while current is not None:
            p = self._profiles.get(current)
            if p is None:
                raise ProfileError(
                    f"profile {out[-1].name if out else name!r} names parent {current!r}, "
                    "which does not exist "
                    f"(profiles: {', '.join(self._profiles)})"
                )
            if p in out:
                raise ProfileError(f"profiles form a cycle: {' -> '.join(x.name for x in [*out, p])}")
            out.append(p)
            current = p.parent
        return tuple(out)

    def resolve(self, profile: str, state: str, key: str) -> tuple[bool, Any]:
        """``(found, value)`` of the default for ``state.key`` from ``profile`` up to the root."""
        for p in self.chain(profile):
            values = p.defaults.get(state)
            if values is not None and key in values:
                return True, values[key]
        return False, None

    def defaults_for(self, profile: str, state: str) -> dict[str, Any]:
        """Every default the chain sets for ``state`` (more specific profiles win)."""
        out: dict[str, Any] = {}
        for p in reversed(self.chain(profile)):
            out.update(p.defaults.get(state, {}))
        return out

    def config(self, profile: str) -> dict[str, Any]:
        """The merged group configuration of ``profile`` (more specific profiles win)."""
        out: dict[str, Any] = {}
        for p in reversed(self.chain(profile)):
            out.update(p.config)
        return out
