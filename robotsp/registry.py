"""The members of one pluggable kind (TSP solvers, metrics, methods, robots), listed explicitly."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from types import MappingProxyType
from typing import Generic, Protocol, TypeVar

from .errors import InputError


class Named(Protocol):
    """Anything registrable: it carries its own name and the name figures and tables show."""

    name: str
    display_name: str


T = TypeVar("T", bound=Named, covariant=True)


class Registry(Generic[T]):
    """A read-only name -> member map built from an explicit list; unknown names raise InputError."""

    def __init__(self, kind: str, members: Iterable[T]):
        self.kind = kind
        items: dict[str, T] = {}
        for m in members:
            if m.name in items:
                raise ValueError(f"{kind} {m.name!r} is listed twice")
            if not isinstance(getattr(m, "display_name", None), str) or not m.display_name:
                raise ValueError(f"{kind} {m.name!r} has no display_name")
            items[m.name] = m
        self._items = MappingProxyType(items)

    def get(self, name: str) -> T:
        try:
            return self._items[name]
        except (KeyError, TypeError):
            raise InputError(
                f"unknown {self.kind} {name!r}; choose one of: {', '.join(self.names())}"
            ) from None

    def display_name(self, name: str) -> str:
        return self.get(name).display_name

    def names(self) -> list[str]:
        return list(self._items)

    def values(self) -> list[T]:
        return list(self._items.values())

    def __contains__(self, name: object) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __repr__(self) -> str:
        return f"Registry({self.kind!r}, {self.names()})"


def display_names(*registries: Registry) -> dict[str, str]:
    """name -> display name over the members of ``registries`` (a later registry wins a shared name)."""
    return {m.name: m.display_name for r in registries for m in r.values()}
