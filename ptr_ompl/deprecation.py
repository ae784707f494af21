"""Names that moved or were renamed stay importable for one release, with a ``DeprecationWarning``.

A module lists its old names in a dict and hands it to :func:`moved_names`,
whose result becomes the module's ``__getattr__`` (PEP 562): the old name
then resolves, on first use, to the object that replaced it, and the warning
names the new one.

>>> import warnings
>>> __getattr__ = moved_names("demo", {"old": ("new home", lambda: 42)})
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     value = __getattr__("old")
>>> value, caught[0].category.__name__, str(caught[0].message)
(42, 'DeprecationWarning', 'demo.old is deprecated and will be removed in the next release: use new home')
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

__all__ = ["moved_names"]


def moved_names(module: str, moved: dict[str, tuple[str, Callable[[], object]]]) -> Callable[[str], object]:
    """A module ``__getattr__`` resolving each old name of ``moved`` (``old -> (new name, loader)``) with a warning."""

    def __getattr__(name: str) -> object:
        if name not in moved:
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        new, load = moved[name]
        warnings.warn(f"{module}.{name} is deprecated and will be removed in the next release: use {new}",
                      DeprecationWarning, stacklevel=2)
        return load()

    return __getattr__
