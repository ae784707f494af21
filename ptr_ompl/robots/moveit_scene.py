"""A MoveIt planning scene and motion-plan request as a robot scene: the user's URDF, their obstacles, their query.

:class:`MoveItScene` is a :class:`~ptr_ompl.robots.pybullet_arm.PybulletArm`:
the robot is the user's URDF (default ``pybullet_data``'s Panda; VAMP's
``panda_spherized.urdf`` works too, loaded without the visual meshes it names
and does not ship), with a fixed base at the origin, and the world is the
scene's collision objects (:mod:`.moveit_yaml`). What it plans:

* **The joints**: those of the request's goal
  (``goal_constraints[0].joint_constraints``), in the URDF's order, each a
  movable joint of the URDF. With an SRDF they must be the movable joints of
  the request's ``group_name`` (chains, joints, links and subgroups resolved
  as MoveIt does); without one, ``group_name`` is recorded and not checked.
* **The start**: the request's ``start_state.joint_state`` for the planned
  joints (every one must be given). Its other joints are not planned: a joint
  that is fixed in the URDF (the sphere model's fingers) keeps the URDF's
  pose and the request's value is not applied; a movable one (pybullet_data's
  prismatic fingers, limited to ``[0, 0.04]``) is held at the request's value,
  clamped to its limits (MotionBenchMaker's 0.065 becomes 0.04, fully open).
  Each such decision is a line in ``notes``. Movable joints the request does
  not name are held at 0 (clamped to their limits).
* **The goal**: the constraints' positions (their tolerances are ignored).
* **Joint limits** from the URDF: joint 4's upper limit is 0.0 in
  ``pybullet_data``'s Panda and 0.0873 in the sphere model, so a problem can be
  valid under one model and not the other.
* **Self-collisions**: an SRDF's ``disable_collisions`` pairs when one is
  given, else the scene's own rule (links moving together, and neighbours in
  the chain, are exempt), as in :class:`~ptr_ompl.robots.panda.PandaScene`.
  The scene's ``allowed_collision_matrix`` is not read.

``faults`` lists why the start or the goal is invalid under the scene's
checker (outside the joint limits, naming the file and the field; in
collision, naming the links and objects): with ``check=True`` (the default)
the first one is raised as :class:`~ptr_ompl.errors.MoveItError`; a problem
set screens its problems with ``check=False`` and reports them
(:func:`screen_problems`).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from ..errors import MoveItError, RobotError
from .moveit_yaml import JointValue, MotionPlanRequest, PlanningScene, read_request, read_scene
from .problem_set import MoveItProblem
from .pybullet_arm import DEFAULT_RESOLUTION, PybulletArm, format_q, pybullet_modules
from .urdf import MOVABLE_TYPES

__all__ = ["MoveItScene", "screen_problems", "WORLD_FRAMES"]

#: Frames an object's ``header.frame_id`` may name besides the URDF's base link (the base is at the origin).
WORLD_FRAMES = ("", "world")


def _field_of_name(value: JointValue) -> str:
    """The field that names ``value``'s joint (its position's sibling ``joint_name``, or the name list entry)."""
    if value.field.endswith(".position"):
        return value.field[: -len(".position")] + ".joint_name"
    return value.field.replace(".position[", ".name[")


class MoveItScene(PybulletArm):
    """The query of a MoveIt motion-plan request in a MoveIt planning scene (see the module's docstring).

    Parameters
    ----------
    scene, request : str, Path, PlanningScene or MotionPlanRequest
        The planning scene and the motion-plan request: YAML files, or what :mod:`.moveit_yaml` read.
    urdf : str or Path, optional
        The robot; default ``pybullet_data``'s ``franka_panda/panda.urdf``.
    srdf : str or Path, optional
        MoveIt's SRDF: its ``disable_collisions`` pairs and its groups.
    resolution : float
        The validity checking resolution the scene recommends (a fraction of the space's extent).
    check : bool
        Raise MoveItError when the start or the goal is invalid (else: read ``faults``).
    name : str, optional
        The problem's name, for ``kind`` (e.g. ``"box/0001"``).
    """

    def __init__(self, scene: str | Path | PlanningScene, request: str | Path | MotionPlanRequest, *,
                 urdf: str | Path | None = None, srdf: str | Path | None = None,
                 resolution: float = DEFAULT_RESOLUTION, check: bool = True, name: str | None = None) -> None:
        pybullet_modules()
        self.scene = scene if isinstance(scene, PlanningScene) else read_scene(scene)
        self.request = request if isinstance(request, MotionPlanRequest) else read_request(request)
        self.notes: list[str] = []
        self.faults: list[str] = []
        self.name = name
        super().__init__(urdf, srdf=srdf, resolution=resolution)
        self.kind = "moveit" if name is None else f"moveit {name}"
        self.space_name = f"R^{len(self.joints)} ({self.request.group} joints of {self.urdf.name})"
        if check and self.faults:
            self.close()
            raise MoveItError(self.faults[0])

    @classmethod
    def from_problem(cls, problem: MoveItProblem, **options) -> MoveItScene:
        """The scene of one problem of a problem set (``options`` as for the constructor)."""
        return cls(problem.scene, problem.request, name=problem.name, **options)

    # -- building ---------------------------------------------------------------------------------

    def _build(self):
        request = self.request
        self._plan(self._planned_joints())
        self._hold_the_others()
        base = self.link_names[-1]
        for i, obj in enumerate(self.scene.objects):
            if obj.frame not in (*WORLD_FRAMES, base):
                raise MoveItError(f"{self.scene.source}: world.collision_objects[{i}].header.frame_id: {obj.frame!r} "
                                  f"is not the robot's base link {base!r} (nor {', '.join(map(repr, WORLD_FRAMES))})")
            self._add_obstacle(obj.id, obj.primitives)
        given = {v.name: v for v in request.start}
        missing = [n for n in self.joint_names if n not in given]
        if missing:
            raise MoveItError(f"{request.source}: start_state.joint_state.name: no value for {missing[0]}, a joint "
                              f"of the goal (group {request.group})")
        goal = {v.name: v for v in request.goal}
        start_values = [given[n] for n in self.joint_names]
        goal_values = [goal[n] for n in self.joint_names]
        self._start = tuple(v.position for v in start_values)
        self._goal = tuple(v.position for v in goal_values)
        self.faults = self._faults("start", "start_state", start_values) + self._faults(
            "goal", "goal_constraints[0]", goal_values)

    def _planned_joints(self):
        request, urdf = self.request, self.urdf.name
        indices = []
        for value in request.goal:
            j = self.joint_index.get(value.name)
            if j is None:
                raise MoveItError(f"{request.source}: {_field_of_name(value)}: {value.name!r} is not a joint of {urdf} "
                                  f"(its joints: {', '.join(self.joint_index)})")
            if j not in self.movable:
                raise MoveItError(f"{request.source}: {_field_of_name(value)}: {value.name!r} is a fixed joint in "
                                  f"{urdf}; a goal constrains movable joints")
            indices.append(j)
        if self.srdf is not None:
            try:
                members = self.srdf.group_joints(request.group, self.urdf_joints)
            except RobotError as exc:        # from the SRDF: the group the request names is not one
                raise MoveItError(f"{request.source}: group_name: {exc}") from None
            types = {j.name: j.type for j in self.urdf_joints}
            movable = sorted(n for n in members if types.get(n) in MOVABLE_TYPES)
            if sorted(v.name for v in request.goal) != movable:
                raise MoveItError(f"{request.source}: goal_constraints[0].joint_constraints: the goal constrains "
                                  f"{', '.join(sorted(v.name for v in request.goal))}; group {request.group!r} of "
                                  f"{self.srdf.source} moves {', '.join(movable)}")
        return sorted(indices)

    def _hold_the_others(self):
        request, urdf = self.request, self.urdf.name
        given = {v.name: v for v in request.start}
        for value in request.start:
            if value.name not in self.joint_index:
                raise MoveItError(f"{request.source}: {_field_of_name(value)}: {value.name!r} is not a joint of {urdf}")
            j = self.joint_index[value.name]
            if j in self.joints:
                continue
            if j not in self.movable:
                self.notes.append(f"{value.name}: a fixed joint in {urdf}; the request's {value.position:g} is not applied")
        for j in self.movable:
            if j in self.joints:
                continue
            name = self.joint_name(j)
            low, high = self.joint_limits(j)
            wanted = given[name].position if name in given else 0.0
            held = min(max(wanted, low), high)
            if name in given and held != wanted:
                self.notes.append(f"{name}: the request's {wanted:g} lies outside [{low:g}, {high:g}] in {urdf}; "
                                  f"held at {held:g}")
            self._hold(j, held)

    def _faults(self, label, field, values):
        source, urdf = self.request.source, self.urdf.name
        faults = []
        for value, (low, high) in zip(values, self.limits):
            if not low <= value.position <= high:
                faults.append(f"{source}: {value.field}: {value.name} = {value.position:.6g} lies outside its limits "
                              f"[{low:.6g}, {high:.6g}] in {urdf}")
        if not faults:
            hits = self.collisions([v.position for v in values])
            if hits:
                faults.append(f"{source}: {field}: the {label} {format_q(v.position for v in values)} is in collision "
                              f"in {urdf}: {hits[0]}" + (f" (and {len(hits) - 1} more contacts)" if len(hits) > 1 else ""))
        return faults


def screen_problems(problems: Iterable[MoveItProblem], **options) -> tuple[list[MoveItProblem],
                                                                            list[tuple[MoveItProblem, list[str]]]]:
    """``(valid, rejected)``: the problems whose start and goal are valid under the scene's checker, and the others
    with their faults (``options`` as for :class:`MoveItScene`: ``urdf``, ``srdf``, ``resolution``).

    Each problem's scene is built, checked and closed; a malformed file still raises MoveItError.
    """
    valid: list[MoveItProblem] = []
    rejected: list[tuple[MoveItProblem, list[str]]] = []
    for problem in problems:
        with MoveItScene.from_problem(problem, check=False, **options) as scene:
            faults = list(scene.faults)
        if faults:
            rejected.append((problem, faults))
        else:
            valid.append(problem)
    return valid, rejected

