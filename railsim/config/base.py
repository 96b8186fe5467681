"""Base model and YAML loading with file/field error messages."""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from railsim.errors import RailsimInputError

M = TypeVar("M", bound=BaseModel)


class StrictModel(BaseModel):
    """Base for every configuration model: unknown keys are errors, and so are NaN and infinite numbers."""

    model_config = ConfigDict(extra="forbid", frozen=False, populate_by_name=True, allow_inf_nan=False)


class _UniqueKeyLoader(yaml.SafeLoader):
    """YAML's safe loader, refusing a key given twice in one mapping (YAML 1.2 requires unique keys;
    PyYAML would silently keep the last value)."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                hash(key)
            except TypeError:
                continue  # an unhashable key: the base class reports it
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    f"while reading the mapping that starts at line {node.start_mark.line + 1}", node.start_mark,
                    f"key '{key}' is given twice (lines {seen[key] + 1} and {key_node.start_mark.line + 1})",
                    key_node.start_mark)
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep=deep)


def safe_load(text):
    """``yaml.safe_load`` that refuses duplicate keys (:class:`_UniqueKeyLoader`)."""
    return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass


def is_file(path) -> bool:
    """``Path(path).is_file()``, False for a name the file system cannot hold (too long, a NUL)."""
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def load_yaml(path: str | Path) -> Any:
    """Read a YAML file, turning I/O and syntax errors into :class:`RailsimInputError`.

    A key given twice in one mapping is an error naming the key and both lines.
    """
    p = Path(path)
    if not is_file(p):
        raise RailsimInputError("file not found", file=str(p))
    try:
        with p.open("r", encoding="utf-8") as fh:
            data = safe_load(fh)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        raise RailsimInputError(f"not valid YAML{where}: {getattr(exc, 'problem', exc)}", file=str(p)) from None
    if data is None:
        raise RailsimInputError("the file is empty; expected a mapping of fields", file=str(p))
    return data


def _clean_loc(loc, data) -> str:
    """Dotted field path without pydantic's union tags (parts that are not keys of the input)."""
    parts = []
    node = data
    for part in loc:
        if isinstance(node, dict) and part in node:
            parts.append(str(part))
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            parts.append(str(part))
            node = node[part]
        elif isinstance(node, dict) and isinstance(part, str) and not str(part).startswith("function-") \
                and part == loc[-1]:
            parts.append(str(part))  # a missing or unknown key at the end
            node = None
        # else: a union tag or validator name: skip it
    return ".".join(parts)


def validation_error_to_input_error(exc: ValidationError, file: str | None, data: Any = None) -> RailsimInputError:
    """Convert the first pydantic error into a message naming the field.

    An unknown key is reported first: a misspelt key usually also makes a required
    field "missing", and the spelling is the user's mistake to see.
    """
    errs = sorted(exc.errors(), key=lambda e: e.get("type") != "extra_forbidden")
    err = errs[0]
    raw = tuple(err.get("loc", ()))
    if data is not None:
        loc = _clean_loc(raw, data)
    else:
        loc = ".".join(str(x) for x in raw if not str(x).startswith("function-"))
    typ = err.get("type", "")
    msg = err.get("msg", "invalid value")
    if typ == "extra_forbidden":
        msg = "unknown field (check the spelling; unknown keys are not allowed)"
    elif typ == "missing":
        msg = "required field is missing"
    else:
        got = err.get("input")
        if got is not None and not isinstance(got, (dict, list)):
            msg = f"{msg} (got {got!r})"
    n = len(exc.errors())
    if n > 1:
        msg += f" [and {n - 1} more error(s)]"
    return RailsimInputError(msg, file=file, field=loc or None)


def load_model(path: str | Path, model: type[M], data: Any | None = None) -> M:
    """Load and validate a YAML file (or already parsed ``data``) into ``model``."""
    if data is None:
        data = load_yaml(path)
    try:
        return model.model_validate(data, context={"file": str(path)})
    except ValidationError as exc:
        raise validation_error_to_input_error(exc, str(path), data) from None
