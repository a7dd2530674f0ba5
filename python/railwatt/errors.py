"""The exceptions of railwatt. Every problem with an input names the file, the field and the reason."""

from __future__ import annotations

from collections.abc import Iterable, Sequence


class SpecError(ValueError):
    """An input (train, topology, profile, options) is invalid.

    ``issues`` lists every problem found as ``(file, field_path, message)``.
    """

    def __init__(self, issues: Iterable[Sequence[str]]) -> None:
        self.issues: list[tuple[str, str, str]] = [(str(i[0]), str(i[1]), str(i[2])) for i in issues]
        super().__init__("\n".join(format_issue(*i) for i in self.issues))


class SimulationError(RuntimeError):
    """A valid input could not be simulated."""


def format_issue(file: str, path: str, message: str) -> str:
    return ": ".join(part for part in (str(file), path, message) if part)


def did_you_mean(name: str, known: Sequence[str]) -> str:
    """The hint for an unknown name: the closest known one, else the known ones."""
    import difflib

    close = difflib.get_close_matches(name, list(known), n=1)
    return f" (did you mean '{close[0]}'?)" if close else f" (known: {', '.join(known)})"
