"""2D frictional disks (thesis Chapter 4): packings, dynamical matrix, spectral estimators,
standing waves, lattice model."""

from granwave_core.disks.dynmat import *  # noqa: F401,F403
from granwave_core.disks.lattice import *  # noqa: F401,F403
from granwave_core.disks.packing import *  # noqa: F401,F403
from granwave_core.disks.spectral import *  # noqa: F401,F403
from granwave_core.disks.waves import *  # noqa: F401,F403
