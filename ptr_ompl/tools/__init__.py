"""Tools that measure the library, each a ``python -m ptr_ompl.tools.<name>`` command.

* :mod:`.calibration`: how close the rebuilt maps' RRT path lengths are to the paper's.
* :mod:`.interpolation_study`: the interpolating post-processors against PTR, the taut string and the optimum.
* :mod:`.reliability`: the discrete-checker trap, long runs, PTR's scaling and worst case.
* :mod:`.dropin_study`: validity calls and lengths through a plain ``si`` (bundled maps, generated mazes).
* :mod:`.se3_study`: TautDropIn against OMPL's simplifiers in SE(3), a rod through a window
  (:mod:`ptr_ompl.robots.rigid_body`), with RRT and RRTConnect.
"""
