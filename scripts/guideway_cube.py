"""Alias of the package's cube reader, guideway.cube (python/guideway/cube.py): the scripts here
(and docs, older notebooks) say ``import guideway_cube as gc``; this finds the package (PYTHONPATH,
an installed guideway, else the source tree's python/) in one place."""

import os
import sys

_PKG = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python")
if os.path.isdir(os.path.join(_PKG, "guideway")) and _PKG not in sys.path:
    sys.path.append(_PKG)  # the source tree's package, after PYTHONPATH and installed ones

from guideway import cube as _cube  # noqa: E402

sys.modules[__name__] = _cube
