"""A small registry of alternative models of one quantity, chosen by explicit name (the ``fluids`` pattern).

Each entry holds the callable, a one-line description and the citation keys the model uses. Registries dispatch
(``REGISTRY[name]`` gives the entry), list themselves for the CLI's ``choices`` and the docs, and an unknown
name raises an :class:`~wheelrail.errors.InputError` that lists the valid ones. Nothing is inferred.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from wheelrail.errors import InputError

__all__ = ["Entry", "Registry"]


@dataclass(frozen=True)
class Entry:
    """One registered entry (a model, a method, a programme, a controller, …).

    Attributes
    ----------
    name : str
    function : callable
        What the entry runs or builds.
    description : str
    citations : tuple of str
        Keys of ``CITATIONS.bib``.
    info : dict
        The entry's own data (parameter loaders, capabilities, fields), read by its callers.
    """

    name: str
    function: Callable[..., Any]
    description: str
    citations: tuple[str, ...] = ()
    info: dict = field(default_factory=dict, compare=False)


class Registry:
    """Name → :class:`Entry`, in registration order.

    Parameters
    ----------
    kind : str
        What the entries are ("tangential model", "normal-contact method", …), for messages.
    """

    def __init__(self, kind: str):
        self.kind = kind
        self._entries: dict[str, Entry] = {}

    def register(self, name: str, function, description: str, citations=(), **info) -> Entry:
        """Add an entry.

        Parameters
        ----------
        name : str
            Its name (looked up without case).
        function : callable
            What the entry runs or builds.
        description : str
            One line, for listings and errors.
        citations : tuple of str
            Keys of ``CITATIONS.bib``.
        **info
            The entry's own data (parameter loaders, capabilities, fields), read by its callers.

        Returns
        -------
        Entry
        """
        if name in self._entries:
            raise ValueError(f"{self.kind} {name!r} is registered twice")
        e = Entry(name, function, description, tuple(citations), dict(info))
        self._entries[name] = e
        return e

    def unregister(self, name: str) -> None:
        """Remove an entry (a plug-in's, a test's toy).

        Parameters
        ----------
        name : str
        """
        self._entries.pop(self[name].name)

    def __getitem__(self, name: str) -> Entry:
        key = name.lower() if isinstance(name, str) else name
        try:
            return self._entries[key]
        except (KeyError, TypeError):
            raise InputError(f"unknown {self.kind} {name!r}; valid: {', '.join(self._entries)}") from None

    def __contains__(self, name) -> bool:
        return isinstance(name, str) and name.lower() in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def names(self) -> list[str]:
        """The registered names (for ``choices=``)."""
        return list(self._entries)

    def describe(self) -> dict[str, str]:
        """Name → one-line description."""
        return {k: e.description for k, e in self._entries.items()}
