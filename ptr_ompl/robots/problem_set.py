"""A MotionBenchMaker problem set: numbered MoveIt scene and request files, from a folder or read from a tar archive.

MotionBenchMaker (Chamzas et al., RA-L 2022) ships its problems as
``problems/<family>_<robot>/sceneNNNN.yaml`` and ``requestNNNN.yaml`` pairs, packed in
``problems.tar.bz2`` (VAMP's copy: ``shared/outside/mbm-panda/``). :func:`read_problem_set`
reads

* a folder: every ``sceneNNNN.yaml`` (or ``.yml``) under it, each with the
  ``requestNNNN.yaml`` beside it; or
* a tar archive (``.tar``, ``.tar.bz2``, ``.tar.gz``, ``.tar.xz``, ...), its members read in
  memory (nothing is extracted to disk; links and other non-files are skipped).

A problem's family is its folder's name without MotionBenchMaker's robot suffix
``_panda`` (``box_panda`` -> ``box``). ``families`` picks families by name (with or
without the suffix), ``count`` the first so many problems of each, in their numbers'
order. Every picked pair is parsed (:mod:`.moveit_yaml`): a malformed file, a scene
without its request, a family asked for that is not there, a truncated archive raise
:class:`~ptr_ompl.errors.MoveItError` naming the file (``archive:member`` in a tar).
Whether a problem's start and goal are valid depends on the robot model:
:func:`~ptr_ompl.robots.moveit_scene.screen_problems` checks them.
"""

from __future__ import annotations

import lzma
import re
import tarfile
import zlib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from ..errors import MoveItError
from .moveit_yaml import MAX_MOVEIT_BYTES, MotionPlanRequest, PlanningScene, parse_request, parse_scene, read_text

__all__ = ["MoveItProblem", "read_problem_set", "problem_families", "ROBOT_SUFFIX", "MAX_FILES"]

ROBOT_SUFFIX = "_panda"
#: Most scene and request files a problem set may hold (MotionBenchMaker's seven Panda families: 1,400).
MAX_FILES = 100_000
_FILE = re.compile(r"^(scene|request)(\d{1,9})\.ya?ml$")


@dataclass(frozen=True)
class MoveItProblem:
    """One problem: its ``family`` and ``number``, the planning ``scene`` and the motion-plan ``request``."""

    family: str
    number: int
    scene: PlanningScene
    request: MotionPlanRequest

    @property
    def name(self) -> str:
        """``family/NNNN``, e.g. ``"box/0001"``."""
        return f"{self.family}/{self.number:04d}"


def _family(folder: str) -> str:
    return folder[: -len(ROBOT_SUFFIX)] if folder.endswith(ROBOT_SUFFIX) and folder != ROBOT_SUFFIX else folder


class _Files:
    """``(family, number) -> {"scene": (source, read_text), "request": ...}`` for every matching file of a set."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.found: dict[tuple[str, int], dict[str, tuple[str, object]]] = {}
        self.folders: dict[str, str] = {}         # family -> the folder it came from (two folders: an error)
        if path.is_dir():
            for file in sorted(path.rglob("*")):
                if file.is_file() and _FILE.match(file.name):
                    self._add(str(file.parent.relative_to(path)), file.parent.name or path.name, file.name,
                              str(file), file)
        elif path.is_file():
            self._read_archive(path)
        else:
            raise MoveItError(f"{path}: no such problem set (a folder of sceneNNNN.yaml/requestNNNN.yaml files, "
                              "or a tar archive of them such as MotionBenchMaker's problems.tar.bz2)")

    def _add(self, folder, folder_name, file_name, source, content):
        if len(self.found) * 2 >= MAX_FILES:
            raise MoveItError(f"{self.path}: more than {MAX_FILES} problem files (ptr_ompl.robots.problem_set.MAX_FILES)")
        match = _FILE.match(file_name)
        assert match is not None
        family = _family(folder_name)
        if self.folders.setdefault(family, folder) != folder:
            raise MoveItError(f"{self.path}: family {family!r} is in two folders: {self.folders[family]!r} and {folder!r}")
        slot = self.found.setdefault((family, int(match.group(2))), {})
        if match.group(1) in slot:
            raise MoveItError(f"{source}: problem {family}/{int(match.group(2)):04d} has two {match.group(1)} files "
                              f"({slot[match.group(1)][0]})")
        slot[match.group(1)] = (source, content)

    def _read_archive(self, path):
        try:
            with tarfile.open(path, "r:*") as archive:
                for member in archive:
                    folder, _, name = member.name.rpartition("/")
                    if not member.isfile() or not _FILE.match(name):
                        continue
                    source = f"{path}:{member.name}"
                    if member.size > MAX_MOVEIT_BYTES:
                        raise MoveItError(f"{source}: {member.size} bytes, above the limit of {MAX_MOVEIT_BYTES} "
                                          "(ptr_ompl.robots.moveit_yaml.MAX_MOVEIT_BYTES)")
                    stream = archive.extractfile(member)
                    raw = b"" if stream is None else stream.read()
                    try:
                        text = raw.decode("utf-8")
                    except UnicodeDecodeError as exc:
                        raise MoveItError(f"{source}: not UTF-8 text ({exc})") from None
                    self._add(folder, folder.rpartition("/")[2] or path.name, name, source, text)
        except (tarfile.TarError, EOFError, OSError, zlib.error, lzma.LZMAError, ValueError) as exc:
            raise MoveItError(f"{path}: not a readable tar archive ({type(exc).__name__}: {exc})") from None

    def families(self) -> dict[str, list[int]]:
        out: dict[str, list[int]] = {}
        for family, number in sorted(self.found):
            out.setdefault(family, []).append(number)
        return out

    def text(self, family, number, kind):
        slot = self.found[(family, number)]
        if kind not in slot:
            other = "scene" if kind == "request" else "request"
            raise MoveItError(f"{slot[other][0]}: problem {family}/{number:04d} has no {kind}{number:04d}.yaml beside it")
        source, content = slot[kind]
        return source, content if isinstance(content, str) else read_text(content)


def problem_families(path: str | Path) -> dict[str, int]:
    """How many problems each family of the set at ``path`` has (nothing is parsed)."""
    return {family: len(numbers) for family, numbers in _Files(Path(path)).families().items()}


def read_problem_set(path: str | Path, *, families: Iterable[str] | None = None,
                     count: int | None = None) -> list[MoveItProblem]:
    """The problems of the set at ``path`` (a folder or a tar archive), family by family, each in number order.

    ``families``: names to pick (``"box"`` or ``"box_panda"``), in that order; default every family, sorted.
    ``count``: the first ``count`` problems of each picked family (default all); MoveItError when a family
    has fewer.
    """
    files = _Files(Path(path))
    known = files.families()
    if not known:
        raise MoveItError(f"{path}: no sceneNNNN.yaml/requestNNNN.yaml files in this problem set")
    picked = sorted(known) if families is None else [_family(str(f)) for f in families]
    for family in picked:
        if family not in known:
            raise MoveItError(f"{path}: no family {family!r} (families: {', '.join(sorted(known))})")
    if count is not None and (isinstance(count, bool) or not isinstance(count, int) or count < 1):
        raise MoveItError(f"{path}: count {count!r} must be a whole number of problems >= 1")
    problems = []
    for family in dict.fromkeys(picked):
        numbers = known[family]
        if count is not None and count > len(numbers):
            raise MoveItError(f"{path}: family {family!r} has {len(numbers)} problems; count {count} asks for more")
        for number in numbers[:count]:
            scene_source, scene_text = files.text(family, number, "scene")
            request_source, request_text = files.text(family, number, "request")
            problems.append(MoveItProblem(family, number, parse_scene(scene_text, scene_source),
                                          parse_request(request_text, request_source)))
    return problems
