"""MoveIt's planning scenes and motion-plan requests, as YAML files, read into plain data.

A planning scene (``moveit_msgs/PlanningScene``) and a motion-plan request
(``moveit_msgs/MotionPlanRequest``) as MoveIt, MotionBenchMaker and VAMP write
them. Nothing here needs pybullet or OMPL: :mod:`.moveit_scene` builds the
robot scene from what this module returns. What is read, ignored and refused
(docs/moveit.md has the same list, with the reasons):

* **Read** from a scene: ``world.collision_objects[]``: ``id``,
  ``header.frame_id``, the object ``pose`` (absent: the identity),
  ``primitives[]`` (``type`` box, sphere or cylinder, as a name or as
  ``shape_msgs/SolidPrimitive``'s code 1, 2, 3; ``dimensions``: a box's full
  extents ``[x, y, z]``, a sphere's ``[radius]``, a cylinder's ``[height,
  radius]`` along its z axis) and one ``primitive_poses[]`` entry per
  primitive, composed with the object pose. A pose is ``position`` and
  ``orientation``, each a YAML list (``[x, y, z]``, ``[x, y, z, w]``) or a
  mapping (``{x: .., y: .., z: ..}``, ``{x: .., y: .., z: .., w: ..}``); a
  quaternion is normalized. From a request: ``group_name``,
  ``start_state.joint_state`` (``name``, ``position``) and
  ``goal_constraints[0].joint_constraints[]`` (``joint_name``, ``position``).
* **Ignored** (listed in ``ignored``): the scene's ``robot_state`` (the
  request's start replaces it), ``allowed_collision_matrix`` (the SRDF or the
  scene's own rule decides self-collisions), ``fixed_frame_transforms``,
  ``name``, ``robot_model_name``, ``is_diff``, ``link_padding``,
  ``link_scale``, ``object_colors``, an object's ``type`` and subframes, and
  the request's ``planner_id``, ``pipeline_id``, ``allowed_planning_time``,
  ``num_planning_attempts``, velocity and acceleration scaling,
  ``workspace_parameters``, ``reference_trajectories``, Cartesian speed
  limits, ``goal_constraints[1:]``, a joint constraint's tolerances and
  weight, the start state's velocities and efforts.
* **Refused** (:class:`~ptr_ompl.errors.MoveItError`, naming the file and the
  field): a file that is not YAML or not a mapping, or over
  :data:`MAX_MOVEIT_BYTES`; a field MoveIt's messages do not have; meshes,
  planes, cones, prisms, octomap data; an object ``operation`` other than ADD;
  path or trajectory constraints; goal position, orientation or visibility
  constraints; attached objects in the start state; a start state whose
  ``multi_dof_joint_state`` moves the base; a missing, non-numeric, NaN or
  infinite number; a dimension count that does not fit the shape, a
  dimension that is not positive; a coordinate or dimension beyond
  :data:`MAX_COORDINATE` metres; a quaternion of length (almost) 0; a joint
  named twice; a position list whose length differs from the name list.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import MoveItError
from ..maps.yaml_text import parse_yaml, real, show

__all__ = ["Pose", "Primitive", "CollisionObject", "PlanningScene", "JointValue", "MotionPlanRequest",
           "read_scene", "read_request", "parse_scene", "parse_request", "read_text", "MAX_MOVEIT_BYTES",
           "MAX_COORDINATE", "SHAPES"]

#: Largest scene or request file read, in bytes (MotionBenchMaker's are 1-5 KiB). PyYAML's pure-Python
#: parser takes seconds per 100 KiB of flow lists: larger files are refused unread.
MAX_MOVEIT_BYTES = 1 << 20
#: Largest coordinate or dimension accepted, in metres (a planning scene is a room, not a continent).
MAX_COORDINATE = 1.0e4
MIN_QUATERNION_NORM = 1.0e-6
#: The primitives read, and how many ``dimensions`` each takes.
SHAPES = {"box": 3, "sphere": 1, "cylinder": 2}
_TYPE_CODES = {1: "box", 2: "sphere", 3: "cylinder", 4: "cone", 5: "prism"}   # shape_msgs/SolidPrimitive
_ADD = (None, 0, "add", "ADD")

_SCENE_READ = ("world",)
_SCENE_IGNORED = ("name", "robot_state", "robot_model_name", "fixed_frame_transforms", "allowed_collision_matrix",
                  "link_padding", "link_scale", "object_colors", "is_diff")
_WORLD_FIELDS = ("collision_objects", "octomap")
_OBJECT_FIELDS = ("header", "pose", "id", "type", "primitives", "primitive_poses", "meshes", "mesh_poses", "planes",
                  "plane_poses", "subframe_names", "subframe_poses", "operation")
_REQUEST_READ = ("group_name", "start_state", "goal_constraints", "path_constraints", "trajectory_constraints")
_REQUEST_IGNORED = ("workspace_parameters", "reference_trajectories", "pipeline_id", "planner_id",
                    "num_planning_attempts", "allowed_planning_time", "max_velocity_scaling_factor",
                    "max_acceleration_scaling_factor", "cartesian_speed_limited_link", "max_cartesian_speed",
                    "cartesian_speed_end_effector_link")
_STATE_FIELDS = ("joint_state", "multi_dof_joint_state", "attached_collision_objects", "is_diff")
_JOINT_STATE_FIELDS = ("header", "name", "position", "velocity", "effort")
_CONSTRAINT_FIELDS = ("name", "joint_constraints", "position_constraints", "orientation_constraints",
                      "visibility_constraints")
_JOINT_CONSTRAINT_FIELDS = ("joint_name", "position", "tolerance_above", "tolerance_below", "weight")


@dataclass(frozen=True)
class Pose:
    """A rigid transform: ``position`` (metres) and ``orientation``, a unit quaternion ``(x, y, z, w)``."""

    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    def compose(self, other: Pose) -> Pose:
        """This transform after ``other``: ``other``'s frame expressed in this pose's parent frame."""
        x1, y1, z1, w1 = self.orientation
        x2, y2, z2, w2 = other.orientation
        orientation = (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                       w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)
        norm = math.sqrt(sum(v * v for v in orientation))
        moved = self.rotate(other.position)
        position = (moved[0] + self.position[0], moved[1] + self.position[1], moved[2] + self.position[2])
        return Pose(position, (orientation[0] / norm, orientation[1] / norm, orientation[2] / norm,
                               orientation[3] / norm))

    def rotate(self, v: Sequence[float]) -> tuple[float, float, float]:
        """The vector ``v`` rotated by the orientation."""
        x, y, z, w = self.orientation
        tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
        return (v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx))


@dataclass(frozen=True)
class Primitive:
    """One solid: ``shape`` (a key of :data:`SHAPES`), its ``dimensions`` (metres) and its pose in the scene's frame."""

    shape: str
    dimensions: tuple[float, ...]
    pose: Pose


@dataclass(frozen=True)
class CollisionObject:
    """A world object: its ``id``, the frame its poses are in (``""`` when the file names none), its solids."""

    id: str
    frame: str
    primitives: tuple[Primitive, ...]


@dataclass(frozen=True)
class PlanningScene:
    """The world of a planning scene: ``objects``, the ``source`` it was read from, the fields not read."""

    source: str
    objects: tuple[CollisionObject, ...]
    ignored: tuple[str, ...] = ()


@dataclass(frozen=True)
class JointValue:
    """A joint's value in a request, with the ``field`` it was read from (for messages)."""

    name: str
    position: float
    field: str


@dataclass(frozen=True)
class MotionPlanRequest:
    """A joint-space query: the planning ``group``, the ``start`` state's joints, the ``goal`` joint constraints."""

    source: str
    group: str
    start: tuple[JointValue, ...]
    goal: tuple[JointValue, ...]
    ignored: tuple[str, ...] = ()


def _fail(where: str, field: str, message: str) -> MoveItError:
    return MoveItError(f"{where}: {field}: {message}")


def _fields(value: Any, allowed: Sequence[str], where: str, field: str) -> Mapping[str, Any]:
    """``value`` as a mapping whose keys are among ``allowed`` (MoveIt's message fields)."""
    if not isinstance(value, Mapping):
        raise _fail(where, field or "the file", f"must be a mapping of fields, not {type(value).__name__} "
                                               f"{show(value)}")
    unknown = [k for k in value if k not in allowed]
    if unknown:
        key = unknown[0] if isinstance(unknown[0], str) and len(unknown[0]) <= 60 else show(unknown[0])
        raise _fail(where, f"{field}.{key}" if field else key,
                    f"not a field of MoveIt's message here (known: {', '.join(allowed)})")
    return value


def _list(value: Any, where: str, field: str, *, empty_ok: bool = True) -> list:
    if value is None:
        value = []
    if not isinstance(value, list):
        raise _fail(where, field, f"must be a list, not {type(value).__name__} {show(value)}")
    if not value and not empty_ok:
        raise _fail(where, field, "must not be empty (it is missing or [])")
    return value


def _refuse_nonempty(value: Any, where: str, field: str, why: str) -> None:
    if _list(value, where, field):
        raise _fail(where, field, f"is not supported: {why}")


def _text(value: Any, where: str, field: str, *, empty_ok: bool = False) -> str:
    if not isinstance(value, str) or (not value and not empty_ok):
        raise _fail(where, field, f"must be a{'' if empty_ok else ' non-empty'} string, not {show(value)}")
    return value


def _number(value: Any, where: str, field: str, *, limit: float | None = MAX_COORDINATE) -> float:
    number = real(value, f"{field}:", where, MoveItError)
    if limit is not None and abs(number) > limit:
        raise _fail(where, field, f"{number!r} lies beyond {limit:g} (ptr_ompl.robots.moveit_yaml.MAX_COORDINATE)")
    return number


def _vector(value: Any, keys: str, where: str, field: str) -> tuple[float, ...]:
    """A point ``[x, y, z]`` / ``{x, y, z}`` or a quaternion ``[x, y, z, w]`` / ``{x, y, z, w}``."""
    if isinstance(value, Mapping):
        _fields(value, tuple(keys), where, field)
        missing = [k for k in keys if k not in value]
        if missing:
            raise _fail(where, f"{field}.{missing[0]}", "is missing")
        return tuple(_number(value[k], where, f"{field}.{k}") for k in keys)
    if not isinstance(value, list) or len(value) != len(keys):
        raise _fail(where, field, f"must be [{', '.join(keys)}] or {{{', '.join(keys)}}}, not {show(value)}")
    return tuple(_number(v, where, f"{field}[{i}]") for i, v in enumerate(value))


def _pose(value: Any, where: str, field: str) -> Pose:
    data = _fields(value, ("position", "orientation"), where, field)
    for key in ("position", "orientation"):
        if key not in data:
            raise _fail(where, f"{field}.{key}", "is missing")
    x, y, z = _vector(data["position"], "xyz", where, f"{field}.position")
    q = _vector(data["orientation"], "xyzw", where, f"{field}.orientation")
    norm = math.sqrt(sum(v * v for v in q))
    if norm < MIN_QUATERNION_NORM:
        raise _fail(where, f"{field}.orientation", f"the quaternion {show(list(q))} has length {norm:.3g}; "
                                                   "a rotation needs a non-zero quaternion")
    return Pose((x, y, z), (q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm))


def _shape(value: Any, where: str, field: str) -> str:
    name = _TYPE_CODES.get(value, value) if isinstance(value, int) and not isinstance(value, bool) else value
    if isinstance(name, str) and name.lower() in SHAPES:
        return name.lower()
    if isinstance(name, str) and name.lower() in ("cone", "prism"):
        raise _fail(where, field, f"a {name.lower()} is not supported (read: {', '.join(SHAPES)})")
    raise _fail(where, field, f"{show(value)} is not a primitive type (read: {', '.join(SHAPES)}, "
                              "or SolidPrimitive's codes 1-3)")


def _primitive(value: Any, pose: Pose, where: str, field: str) -> Primitive:
    data = _fields(value, ("type", "dimensions", "polygon"), where, field)
    if "type" not in data:
        raise _fail(where, f"{field}.type", "is missing")
    shape = _shape(data["type"], where, f"{field}.type")
    dims = _list(data.get("dimensions"), where, f"{field}.dimensions")
    if len(dims) != SHAPES[shape]:
        meaning = {"box": "[x, y, z]", "sphere": "[radius]", "cylinder": "[height, radius]"}[shape]
        raise _fail(where, f"{field}.dimensions", f"a {shape} takes {SHAPES[shape]} value{'s' * (SHAPES[shape] > 1)} "
                                                  f"{meaning}, got {len(dims)}")
    values = tuple(_number(v, where, f"{field}.dimensions[{i}]") for i, v in enumerate(dims))
    for i, v in enumerate(values):
        if not v > 0:
            raise _fail(where, f"{field}.dimensions[{i}]", f"{v!r} must be > 0 (metres)")
    return Primitive(shape, values, pose)


def _object(value: Any, where: str, field: str) -> CollisionObject:
    data = _fields(value, _OBJECT_FIELDS, where, field)
    name = _text(data.get("id"), where, f"{field}.id")
    if data.get("operation") not in _ADD:
        raise _fail(where, f"{field}.operation", f"{show(data['operation'])}: only ADD (0) is supported")
    for key, why in (("meshes", "meshes are not read"), ("planes", "planes are not read")):
        _refuse_nonempty(data.get(key), where, f"{field}.{key}", why)
    frame = ""
    if data.get("header") is not None:
        header = _fields(data["header"], ("frame_id", "stamp", "seq"), where, f"{field}.header")
        frame = _text(header.get("frame_id", ""), where, f"{field}.header.frame_id", empty_ok=True)
    base = Pose() if data.get("pose") is None else _pose(data["pose"], where, f"{field}.pose")
    primitives = _list(data.get("primitives"), where, f"{field}.primitives", empty_ok=False)
    poses = _list(data.get("primitive_poses"), where, f"{field}.primitive_poses")
    if len(poses) != len(primitives):
        raise _fail(where, f"{field}.primitive_poses", f"{len(poses)} poses for {len(primitives)} primitives")
    solids = tuple(_primitive(p, base.compose(_pose(q, where, f"{field}.primitive_poses[{i}]")), where,
                              f"{field}.primitives[{i}]") for i, (p, q) in enumerate(zip(primitives, poses)))
    return CollisionObject(name, frame, solids)


def read_text(path: str | Path) -> str:
    """The text of a scene or request file; MoveItError for a missing, unreadable or oversized one."""
    path = Path(path)
    try:
        if path.is_file() and path.stat().st_size > MAX_MOVEIT_BYTES:
            raise MoveItError(f"{path}: the file has {path.stat().st_size} bytes, above the limit of "
                              f"{MAX_MOVEIT_BYTES} (ptr_ompl.robots.moveit_yaml.MAX_MOVEIT_BYTES); refused before parsing")
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MoveItError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise MoveItError(f"{path}: cannot be read as UTF-8 text ({exc})") from None


def _document(text: str, where: str) -> Mapping[str, Any]:
    if len(text) > MAX_MOVEIT_BYTES:
        raise MoveItError(f"{where}: {len(text)} characters, above the limit of {MAX_MOVEIT_BYTES} "
                          "(ptr_ompl.robots.moveit_yaml.MAX_MOVEIT_BYTES); refused before parsing")
    data = parse_yaml(text, where, MoveItError, kind="MoveIt", fast=True)
    if not isinstance(data, Mapping):
        raise MoveItError(f"{where}: a MoveIt file must be a mapping of fields, not {type(data).__name__}")
    return data


def parse_scene(text: str, source: str) -> PlanningScene:
    """The planning scene in ``text`` (``source`` names it in messages)."""
    data = _fields(_document(text, source), _SCENE_READ + _SCENE_IGNORED, source, "")
    world = _fields({} if data.get("world") is None else data["world"], _WORLD_FIELDS, source, "world")
    octomap = world.get("octomap")
    if isinstance(octomap, Mapping) and isinstance(octomap.get("octomap"), Mapping) \
            and octomap["octomap"].get("data"):
        raise _fail(source, "world.octomap", "is not supported: octomaps are not read")
    objects = tuple(_object(o, source, f"world.collision_objects[{i}]")
                    for i, o in enumerate(_list(world.get("collision_objects"), source, "world.collision_objects")))
    ids = [o.id for o in objects]
    for i, name in enumerate(ids):
        if name in ids[:i]:
            raise _fail(source, f"world.collision_objects[{i}].id", f"{name!r} names two objects")
    return PlanningScene(source, objects, tuple(k for k in data if k in _SCENE_IGNORED))


def _joint_state(value: Any, where: str) -> tuple[JointValue, ...]:
    state = _fields(value, _STATE_FIELDS, where, "start_state")
    _refuse_nonempty(state.get("attached_collision_objects"), where, "start_state.attached_collision_objects",
                     "attached objects are not read")
    multi = state.get("multi_dof_joint_state")
    if multi is not None:
        multi = _fields(multi, ("header", "joint_names", "transforms", "twist", "wrench"), where,
                        "start_state.multi_dof_joint_state")
        for i, transform in enumerate(_list(multi.get("transforms"), where, "start_state.multi_dof_joint_state.transforms")):
            field = f"start_state.multi_dof_joint_state.transforms[{i}]"
            parts = _fields(transform, ("translation", "rotation"), where, field)
            moved = _vector(parts.get("translation", [0, 0, 0]), "xyz", where, f"{field}.translation")
            turned = _vector(parts.get("rotation", [0, 0, 0, 1]), "xyzw", where, f"{field}.rotation")
            if any(moved) or turned[:3] != (0.0, 0.0, 0.0):
                raise _fail(where, field, "a moved base is not supported (the robot's base is fixed at the origin)")
    joints = _fields({} if state.get("joint_state") is None else state["joint_state"], _JOINT_STATE_FIELDS, where, "start_state.joint_state")
    names = _list(joints.get("name"), where, "start_state.joint_state.name")
    positions = _list(joints.get("position"), where, "start_state.joint_state.position")
    if len(names) != len(positions):
        raise _fail(where, "start_state.joint_state.position", f"{len(positions)} positions for {len(names)} names")
    values = []
    for i, (name, position) in enumerate(zip(names, positions)):
        name = _text(name, where, f"start_state.joint_state.name[{i}]")
        if name in names[:i]:
            raise _fail(where, f"start_state.joint_state.name[{i}]", f"{name!r} is named twice")
        field = f"start_state.joint_state.position[{i}]"
        values.append(JointValue(name, _number(position, where, field), field))
    return tuple(values)


def _goal(value: Any, where: str) -> tuple[JointValue, ...]:
    goals = _list(value, where, "goal_constraints", empty_ok=False)
    goal = _fields(goals[0], _CONSTRAINT_FIELDS, where, "goal_constraints[0]")
    for key in ("position_constraints", "orientation_constraints", "visibility_constraints"):
        _refuse_nonempty(goal.get(key), where, f"goal_constraints[0].{key}", "only joint-space goals are read")
    values: list[JointValue] = []
    for i, c in enumerate(_list(goal.get("joint_constraints"), where, "goal_constraints[0].joint_constraints",
                                empty_ok=False)):
        field = f"goal_constraints[0].joint_constraints[{i}]"
        c = _fields(c, _JOINT_CONSTRAINT_FIELDS, where, field)
        name = _text(c.get("joint_name"), where, f"{field}.joint_name")
        if any(v.name == name for v in values):
            raise _fail(where, f"{field}.joint_name", f"{name!r} is constrained twice")
        if "position" not in c:
            raise _fail(where, f"{field}.position", "is missing")
        values.append(JointValue(name, _number(c["position"], where, f"{field}.position"), f"{field}.position"))
    return tuple(values)


def _no_constraints(value: Any, where: str, field: str) -> None:
    """Refuse path or trajectory constraints that constrain something (empty ones are what MoveIt writes)."""
    if value is None:
        return
    data = _fields(value, _CONSTRAINT_FIELDS + ("constraints",), where, field)
    for key in _CONSTRAINT_FIELDS[1:] + ("constraints",):
        _refuse_nonempty(data.get(key), where, f"{field}.{key}", "planning under constraints is not read")


def parse_request(text: str, source: str) -> MotionPlanRequest:
    """The motion-plan request in ``text`` (``source`` names it in messages)."""
    data = _fields(_document(text, source), _REQUEST_READ + _REQUEST_IGNORED, source, "")
    for key in ("path_constraints", "trajectory_constraints"):
        _no_constraints(data.get(key), source, key)
    group = _text(data.get("group_name"), source, "group_name")
    if "start_state" not in data:
        raise _fail(source, "start_state", "is missing")
    start = _joint_state(data["start_state"], source)
    goal = _goal(data.get("goal_constraints"), source)
    ignored = [k for k in data if k in _REQUEST_IGNORED]
    if len(data["goal_constraints"]) > 1:
        ignored.append("goal_constraints[1:]")
    return MotionPlanRequest(source, group, start, goal, tuple(ignored))


def read_scene(path: str | Path) -> PlanningScene:
    """The planning scene of the YAML file at ``path``."""
    return parse_scene(read_text(path), str(path))


def read_request(path: str | Path) -> MotionPlanRequest:
    """The motion-plan request of the YAML file at ``path``."""
    return parse_request(read_text(path), str(path))
