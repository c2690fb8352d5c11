"""RoboTSP+'s GTSP local search, at its former import path: see ``robotsp.gtsp.search``."""

from .gtsp.search import *  # noqa: F403
from .gtsp.search import __all__  # noqa: F401
