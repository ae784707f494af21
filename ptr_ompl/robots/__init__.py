"""Robots and scenes beyond the point robot: spaces, exact state tests, start and goal.

* :mod:`.rigid_body`: :class:`~.rigid_body.RodThroughWindow`, a rod in SE(3) through a window in a wall.
"""
