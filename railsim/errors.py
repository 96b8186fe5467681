"""Errors that reach the user as one clear message (never a traceback)."""

from __future__ import annotations


def printable(text: str) -> str:
    """``text`` on one line: control characters (a newline in a value, an escape code) shown as
    Python escapes (``\\n``, ``\\x1e``), so that a message stays one literal line."""
    import unicodedata

    text = str(text)
    if all(ch.isprintable() for ch in text):
        return text
    return "".join(ch if ch.isprintable() or unicodedata.category(ch) == "Zs"
                   else repr(ch)[1:-1] for ch in text)


class RailsimInputError(ValueError):
    """Bad user input: names the file, the field and what was expected.

    Parameters
    ----------
    message : str
        What is wrong and what was expected.
    file : str or None
        The file the input came from (``None`` for command-line options).
    field : str or None
        The dotted path of the offending field inside that file.
    """

    def __init__(self, message: str, file: str | None = None, field: str | None = None):
        self.message = printable(message)
        self.file = None if file is None else printable(str(file))
        self.field = None if field is None else printable(str(field))
        super().__init__(self.__str__())

    def __str__(self) -> str:  # pragma: no cover - trivial
        where = []
        if self.file:
            where.append(self.file)
        if self.field:
            where.append(f"field '{self.field}'")
        prefix = ": ".join([", ".join(where)]) if where else ""
        return f"{prefix}: {self.message}" if prefix else self.message


class ProfileError(RailsimInputError):
    """A wheel or rail profile that cannot be used (too few points, loop, units...)."""
