"""A robot's description files read for collision checking: the URDF (checked, without its visuals) and an SRDF.

* :func:`check_urdf`: the URDF's XML root, or a one-line
  :class:`~ptr_ompl.errors.RobotError` (pybullet would print its parser's errors
  and say only "Cannot load URDF file").
* :func:`collision_urdf`: a copy of the URDF without its ``<visual>`` elements,
  for pybullet to load: a scene checks collisions and draws nothing, and a URDF
  may name visual meshes that are not there (VAMP's ``panda_spherized.urdf``
  does). Collision mesh file names are made absolute (relative ones and
  ``package://`` ones, looked up from the URDF's folder upwards, as pybullet
  does), so that the copy loads from anywhere.
* :func:`urdf_joints`: the URDF's joints (name, type, parent and child link).
* :func:`read_srdf`: MoveIt's semantic description: the ``disable_collisions``
  link pairs (never checked against each other) and the planning groups, with
  :meth:`Srdf.group_joints` resolving a group (chains, joints, links,
  subgroups) to its joint names.
"""

from __future__ import annotations

import contextlib
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree

from ..errors import RobotError

__all__ = ["check_urdf", "collision_urdf", "urdf_joints", "UrdfJoint", "Srdf", "read_srdf", "MOVABLE_TYPES"]

MOVABLE_TYPES = ("revolute", "continuous", "prismatic")


def _parse_xml(path: Path, what: str) -> ElementTree.Element:
    if not path.is_file():
        raise RobotError(f"{what} {str(path)!r}: no such file")
    try:
        return ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError, UnicodeDecodeError, ValueError) as error:
        raise RobotError(f"{what} {str(path)!r} is not readable XML ({error})") from None


def check_urdf(path: Path) -> ElementTree.Element:
    """The root element of the URDF at ``path``; RobotError unless it is an XML file whose root is ``<robot>``."""
    root = _parse_xml(path, "URDF")
    if root.tag != "robot":
        raise RobotError(f"URDF {str(path)!r}: its root element is <{root.tag}>, not <robot>")
    return root


def _mesh_file(name: str, folder: Path) -> str:
    """``name`` as an absolute path, found as pybullet finds it (the URDF's folder, then its parents); else unchanged."""
    relative = name[len("package://"):] if name.startswith("package://") else name
    if Path(relative).is_absolute():
        return relative
    for base in (folder, *folder.parents):
        if (base / relative).is_file():
            return str(base / relative)
    return name


@contextlib.contextmanager
def collision_urdf(path: Path, root: ElementTree.Element) -> Iterator[Path]:
    """A temporary copy of the URDF ``root`` (read from ``path``) without ``<visual>`` elements, deleted on exit."""
    copy = ElementTree.fromstring(ElementTree.tostring(root))
    for link in copy.iter("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
    for mesh in copy.iter("mesh"):
        if mesh.get("filename"):
            mesh.set("filename", _mesh_file(mesh.get("filename", ""), path.resolve().parent))
    with tempfile.TemporaryDirectory(prefix="ptr_ompl_urdf_") as folder:
        target = Path(folder) / path.name
        ElementTree.ElementTree(copy).write(target, encoding="utf-8", xml_declaration=True)
        yield target


@dataclass(frozen=True)
class UrdfJoint:
    """A URDF joint: its ``name``, ``type`` (``revolute``, ``fixed``, ...) and the links it joins."""

    name: str
    type: str
    parent: str
    child: str


def urdf_joints(root: ElementTree.Element) -> list[UrdfJoint]:
    """The joints of the URDF ``root``, in file order."""
    joints = []
    for joint in root.findall("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        joints.append(UrdfJoint(joint.get("name", ""), joint.get("type", ""),
                                "" if parent is None else parent.get("link", ""),
                                "" if child is None else child.get("link", "")))
    return joints


@dataclass(frozen=True)
class Srdf:
    """What a scene reads from an SRDF: the ``disabled`` link pairs and the planning ``groups``.

    ``groups`` maps a group's name to its ``(kind, values)`` entries: ``("chain", (base, tip))``,
    ``("joint", name)``, ``("link", name)``, ``("group", name)``.
    """

    source: str
    disabled: frozenset[frozenset[str]]
    groups: dict[str, tuple[tuple[str, object], ...]] = field(default_factory=dict)

    def allows(self, link_a: str, link_b: str) -> bool:
        """False when the SRDF disables collisions between the two links."""
        return frozenset((link_a, link_b)) not in self.disabled

    def group_joints(self, group: str, joints: list[UrdfJoint], _seen: frozenset[str] = frozenset()) -> list[str]:
        """The names of the joints of ``group`` (MoveIt's rules for chains, joints, links and subgroups).

        A chain holds the joints on the way from its base link to its tip link; a link brings its parent
        joint. RobotError for an unknown group or link, a chain that is not one, a group that contains itself.
        """
        if group not in self.groups:
            raise RobotError(f"SRDF {self.source!r}: no group {group!r} (groups: {', '.join(sorted(self.groups))})")
        if group in _seen:
            raise RobotError(f"SRDF {self.source!r}: group {group!r} contains itself")
        by_child = {j.child: j for j in joints}
        names: list[str] = []
        for kind, value in self.groups[group]:
            if kind == "group":
                found = self.group_joints(str(value), joints, _seen | {group})
            elif kind == "joint":
                found = [str(value)]
            elif kind == "link":
                found = [by_child[str(value)].name] if str(value) in by_child else []
            else:
                base, tip = value if isinstance(value, tuple) else ("", "")
                found, link = [], tip
                while link != base:
                    if link not in by_child:
                        raise RobotError(f"SRDF {self.source!r}: group {group!r}: no chain from {base!r} to {tip!r} "
                                         "in the URDF")
                    found.insert(0, by_child[link].name)
                    link = by_child[link].parent
            names += [n for n in found if n not in names]
        return names


def read_srdf(path: str | Path) -> Srdf:
    """The ``disable_collisions`` pairs and groups of the SRDF at ``path``; RobotError naming the file otherwise."""
    path = Path(path)
    root = _parse_xml(path, "SRDF")
    if root.tag != "robot":
        raise RobotError(f"SRDF {str(path)!r}: its root element is <{root.tag}>, not <robot>")
    disabled = set()
    for i, pair in enumerate(root.findall("disable_collisions")):
        a, b = pair.get("link1"), pair.get("link2")
        if not a or not b:
            raise RobotError(f"SRDF {str(path)!r}: disable_collisions[{i}] needs link1 and link2")
        disabled.add(frozenset((a, b)))
    groups: dict[str, tuple[tuple[str, object], ...]] = {}
    for element in root.findall("group"):
        name = element.get("name")
        if not name:
            raise RobotError(f"SRDF {str(path)!r}: a <group> has no name")
        entries: list[tuple[str, object]] = []
        for child in element:
            if child.tag == "chain":
                entries.append(("chain", (child.get("base_link", ""), child.get("tip_link", ""))))
            elif child.tag in ("joint", "link", "group") and child.get("name"):
                entries.append((child.tag, child.get("name", "")))
        groups[name] = tuple(entries)
    return Srdf(str(path), frozenset(disabled), groups)
