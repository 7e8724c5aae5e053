"""safeset: reachable sets and safe sets of linear sampled-data systems.

Sets are classes with numpy arrays (``Zonotope(c, G)`` with one generator per column of ``G``);
``reach``, ``synthesize``, ``simulate``, ``mpc``, ``identify``, ``traffic`` and ``filter_run`` run
the jobs of the ``safeset`` CLI and return the dicts the CLI writes as JSON result files. Errors
are raised as :class:`Error` subclasses (see :mod:`safeset.errors`) with the CLI's messages.
:mod:`safeset.draw` draws sets, reachable sets, trajectories and the MPC figures on a matplotlib
Axes (``plot`` writes SVG files); :mod:`safeset.batch` runs many CLI jobs on a Dask cluster
(``safeset batch``).
"""

from .errors import (
    Error,
    InfeasibleError,
    InternalError,
    InvalidInputError,
    IoError,
    NotCertifiedError,
    SolverError,
)
from ._safeset import (
    Ellipsoid,
    HPolytope,
    Interval,
    MpcController,
    SafetyFilter,
    Spec,
    Zonotope,
    __version__,
    contained_in,
    containment_margin,
    containment_slack,
    convex_hull_over,
    filter_run,
    hausdorff_distance,
    hausdorff_distance_upper_bound,
    identify,
    is_contained,
    load_spec,
    mpc,
    plot,
    reach,
    reduce,
    simulate,
    synthesize,
    traffic,
)
from . import draw

__all__ = [
    "Ellipsoid",
    "Error",
    "HPolytope",
    "InfeasibleError",
    "InternalError",
    "Interval",
    "InvalidInputError",
    "MpcController",
    "IoError",
    "NotCertifiedError",
    "SafetyFilter",
    "SolverError",
    "Spec",
    "Zonotope",
    "__version__",
    "contained_in",
    "draw",
    "containment_margin",
    "containment_slack",
    "convex_hull_over",
    "filter_run",
    "hausdorff_distance",
    "hausdorff_distance_upper_bound",
    "identify",
    "is_contained",
    "load_spec",
    "mpc",
    "plot",
    "reach",
    "reduce",
    "simulate",
    "synthesize",
    "traffic",
]
