"""The robot kinds ``--robot KIND [ARGS ...]`` knows, and :func:`make_robot`, which builds one."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ..errors import ParameterError
from .base import RobotScene
from .kinematic_chain import make_kinematic_chain
from .planar import make_box, make_car
from .planar_arm import make_planar_arm

__all__ = ["ROBOT_KINDS", "ROBOT_USAGE", "MAPLESS_KINDS", "make_robot", "robot_args", "needs_map"]


# kind -> factory(world or None, the arguments after the kind) -> RobotScene
ROBOT_KINDS: dict[str, Callable[..., RobotScene]] = {
    "box": make_box,
    "car": make_car,
    "panda": lambda world, args: make_panda(args),
    "rod": lambda world, args: make_rod(args),
    "arm": make_planar_arm,
    "chain": lambda world, args: make_kinematic_chain(args),
    # ---- more kinds go here, with their import at the top
}
# how each kind is called, for error messages and --help
ROBOT_USAGE = {"box": "box W H", "car": "car dubins|reeds RADIUS", "arm": "arm N",
               "panda": "panda [URDF] [query=NAME]", "rod": "rod", "chain": "chain N"}
# kinds that bring their own world: --maps does not apply, the factory gets world None
MAPLESS_KINDS = frozenset({"panda", "rod", "chain"})


def make_panda(args: Sequence[str]) -> RobotScene:
    """``panda [URDF] [query=NAME]``: the Franka Panda before a table and a shelf (:mod:`.panda`; the ``arm`` extra).

    ``query=NAME`` picks where the hand starts and ends (a name of ``panda.QUERIES``; default ``shelf``).
    A word ``KEY=VALUE`` whose key is a plain name is an option (``query`` the only one); any other
    word is the URDF file, so a path with ``=`` in it still names one.
    """
    urdf: list[str] = []
    query: str | None = None
    for word in map(str, args):
        key, sep, value = word.partition("=")
        if not (sep and key.isidentifier()):
            urdf.append(word)
        elif key != "query":
            raise ParameterError(f"--robot {ROBOT_USAGE['panda']}: unknown option {key!r} in {word!r}; "
                                 "the Panda's one option is query=NAME")
        elif query is not None or not value:
            raise ParameterError(f"--robot {ROBOT_USAGE['panda']}: {word!r}: give query=NAME once, with a NAME")
        else:
            query = value
    if len(urdf) > 1:
        raise ParameterError(f"--robot panda takes at most one URDF file and query=NAME; got {' '.join(args)!r}")
    from .panda import PandaScene      # loads pybullet: RobotError naming the extra when it is missing

    if query is None:
        return PandaScene(urdf[0] if urdf else None)
    return PandaScene(urdf[0] if urdf else None, query=query)


def make_rod(args: Sequence[str]) -> RobotScene:
    """``rod``: a 0.6 x 0.1 x 0.1 rod in SE(3) through a window in a wall (:mod:`.rigid_body`)."""
    if args:
        raise ParameterError(f"--robot rod takes no arguments; got {' '.join(args)!r}")
    from .rigid_body import RodThroughWindow

    return RodThroughWindow()


def robot_args(robot: str | Sequence | None) -> list[str] | None:
    """``--robot``'s words as strings: ``"car dubins 20"`` or ``["car", "dubins", "20"]``.

    Two numbers alone (``--robot 20 10``, or ``robot=(20, 10)`` from Python) are the short form of
    ``box 20 10``.
    """
    if robot is None:
        return None
    words = robot.split() if isinstance(robot, str) else [f"{v:g}" if isinstance(v, (int, float)) and
                                                          not isinstance(v, bool) else str(v) for v in robot]
    if not words:
        raise ParameterError("--robot needs a kind: " + ", ".join(ROBOT_USAGE[k] for k in ROBOT_KINDS))
    try:
        float(words[0])
    except ValueError:
        return words
    return ["box", *words]


def needs_map(words: Sequence[str]) -> bool:
    """False for a kind that brings its own world (``--maps`` does not apply), True otherwise."""
    return words[0] not in MAPLESS_KINDS


def make_robot(world, args: Sequence[str]) -> RobotScene:
    """The :class:`RobotScene` that ``--robot KIND [ARGS ...]`` names, in ``world`` (None for a mapless kind).

    Raises :class:`~ptr_ompl.errors.ParameterError` (one line) for an unknown kind or bad arguments.
    """
    words = robot_args(args)
    if words is None:
        raise ParameterError("make_robot needs --robot's words, e.g. ['car', 'dubins', '20']")
    kind, rest = words[0], words[1:]
    factory = ROBOT_KINDS.get(kind)
    if factory is None:
        raise ParameterError(f"unknown robot kind {kind!r}; choose from "
                             + ", ".join(ROBOT_USAGE.get(k, k) for k in ROBOT_KINDS))
    return factory(None if kind in MAPLESS_KINDS else world, rest)
