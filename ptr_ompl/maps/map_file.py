"""The JSON map file format (version 1): reading a file into a checked dict, and writing one.

:func:`read_map_json` parses a file strictly (UTF-8, no ``NaN``/``Infinity``,
no field given twice), :func:`check_map_fields` checks the top level (required
and allowed fields, format name, version), and :func:`format_map_json` writes
a dict back with one obstacle per line. :class:`~ptr_ompl.maps.PolygonMap`'s
``from_file``/``to_file`` use them; the format is documented in ``docs/maps.md``.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import MapError

__all__ = ["FORMAT_NAME", "FORMAT_VERSION", "REQUIRED_FIELDS", "OPTIONAL_FIELDS", "read_map_json",
           "check_fields", "check_format_version", "check_map_fields", "format_map_json"]

FORMAT_NAME = "ptr-ompl-map"
FORMAT_VERSION = 1
REQUIRED_FIELDS = ("version", "width", "height", "start", "goal", "obstacles")
OPTIONAL_FIELDS = ("format", "name", "description", "step", "origin", "pinches", "units")


def read_map_json(path):
    """The JSON object of the map file ``path`` (its ``name`` defaults to the file's stem); errors name the file.

    The value is not checked beyond being valid, strict JSON: see :func:`check_map_fields`.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MapError(f"{path}: no such map file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise MapError(f"{path}: cannot be read as UTF-8 text ({exc})") from None

    def reject_constant(token):
        raise MapError(f"{path}: {token} is not allowed; map numbers must be finite")

    def reject_duplicates(pairs):
        # json keeps the last of two equal keys: a second "obstacles" would silently drop the first
        seen = set()
        for key, _ in pairs:
            if key in seen:
                raise MapError(f"{path}: field {key!r} appears twice; each field may appear only once")
            seen.add(key)
        return dict(pairs)

    try:
        data = json.loads(text, parse_constant=reject_constant, object_pairs_hook=reject_duplicates)
    except json.JSONDecodeError as exc:
        raise MapError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno} column {exc.colno})") from None
    except MapError:
        raise
    except ValueError as exc:  # e.g. an integer literal beyond Python's 4300-digit conversion limit
        raise MapError(f"{path}: not a valid map file ({exc})") from None
    except RecursionError:
        raise MapError(f"{path}: nested too deeply to be a map file") from None
    if isinstance(data, dict) and "name" not in data:
        data = dict(data, name=path.stem)
    return data


def check_format_version(data, where, *, show=repr):
    """Raise a MapError unless ``data``'s optional ``format`` is this format's name and its ``version`` 1.

    ``show`` writes the offending value into the message (image sources pass a shortened repr).
    """
    if "format" in data and data["format"] != FORMAT_NAME:
        raise MapError(f"{where}: format {show(data['format'])} is not {FORMAT_NAME!r}")
    version = data["version"]
    if isinstance(version, bool) or version != FORMAT_VERSION:
        raise MapError(f"{where}: version {show(version)} is not supported; this ptr_ompl reads version "
                       f"{FORMAT_VERSION}")


def check_fields(data, where, required, optional=None, *, needs=None, kind=""):
    """Raise a MapError naming the fields of ``required`` missing from the dict ``data``, then, unless
    ``optional`` is None, the fields in neither tuple.

    The map files, their image sources and ROS map YAMLs share it. ``needs``
    ends the missing-field message (default ``"required: <the fields>"``);
    ``kind`` (such as ``" for an image source"``) follows the unknown ones.

    >>> check_fields({"a": 1, "c": 2}, "f.json", ("a",), ("b",))
    Traceback (most recent call last):
    ...
    ptr_ompl.errors.MapError: f.json: unknown field(s) 'c'; allowed: a, b
    """
    missing = [f for f in required if f not in data]
    if missing:
        raise MapError(f"{where}: missing field(s) {', '.join(map(repr, missing))}; "
                       f"{needs or 'required: ' + ', '.join(required)}")
    if optional is not None:
        extra = sorted(set(data) - set(required) - set(optional))
        if extra:
            raise MapError(f"{where}: unknown field(s) {', '.join(map(repr, extra))}{kind}; "
                           f"allowed: {', '.join(required + optional)}")


def check_map_fields(data, where):
    """Raise a MapError unless ``data`` is a dict with the format's fields, name and version."""
    if not isinstance(data, dict):
        raise MapError(f"{where}: the top level must be a JSON object, not {type(data).__name__}")
    check_fields(data, where, REQUIRED_FIELDS, OPTIONAL_FIELDS)
    check_format_version(data, where, show=repr)
    if not isinstance(data["obstacles"], list):
        raise MapError(f"{where}: obstacles {data['obstacles']!r} must be a list of polygons")


def format_map_json(data):
    """The text of a map file for the dict ``data`` (as ``PolygonMap.to_dict`` gives it).

    Scalars and points one per line, then every pinch point and every obstacle on a line of its own.
    """
    lines = []
    for key, value in data.items():
        if key in ("pinches", "obstacles"):
            rows = ",\n".join("    " + json.dumps(v) for v in value)
            lines.append(f'  "{key}": [\n' + rows + ("\n" if rows else "") + "  ]")
        else:
            lines.append(f"  {json.dumps(key)}: {json.dumps(value)}")
    return "{\n" + ",\n".join(lines) + "\n}\n"
