"""Every numerical tolerance shapecli uses, each with the reason for its value.

Lengths are relative to the task's size (the largest extent of its contact points and
mechanism geometry) unless the name says otherwise; angles are in radians.

The constants live with the lowest layer that reads them (``synthesis``, ``checks``,
``export``, ``physics``, ``search``, ``hold``, each a module here); every one is read as
``tolerances.NAME``.
"""

from shapecli.tolerances.checks import *  # noqa: F403
from shapecli.tolerances.checks import __all__ as _checks
from shapecli.tolerances.export import *  # noqa: F403
from shapecli.tolerances.export import __all__ as _export
from shapecli.tolerances.hold import *  # noqa: F403
from shapecli.tolerances.hold import __all__ as _hold
from shapecli.tolerances.mesh import *  # noqa: F403
from shapecli.tolerances.mesh import __all__ as _mesh
from shapecli.tolerances.outline import *  # noqa: F403
from shapecli.tolerances.outline import __all__ as _outline
from shapecli.tolerances.physics import *  # noqa: F403
from shapecli.tolerances.physics import __all__ as _physics
from shapecli.tolerances.search import *  # noqa: F403
from shapecli.tolerances.search import __all__ as _search
from shapecli.tolerances.synthesis import *  # noqa: F403
from shapecli.tolerances.synthesis import __all__ as _synthesis

__all__ = [*_synthesis, *_checks, *_export, *_physics, *_search, *_outline, *_mesh, *_hold]
