"""nullspace: closed-form solvers and the redundancy-resolution analysis of planar arms.

Describe an arm by keywords, TOML or a Robotics Toolbox model; evaluate its forward
kinematics, Jacobian, task Hessians, manipulability with its gradient and Hessian and the
null basis with numpy; run the analysis of *On the Singularities of Optimality
Constraint-based Resolved Motion Methods for a Redundant Manipulator* (the self-motion
manifold's critical points, tracking, the singularity-free space) and write its figures.

>>> import nullspace
>>> arm = nullspace.Arm(joints=[nullspace.revolute(3.0), nullspace.revolute(2.5), nullspace.revolute(2.0)])
>>> arm.evaluate([0.0, 1.0, -0.5])["jacobian"].shape
(2, 3)
"""

from . import _native, errors
from .arm import MAX_JOINTS, Arm, Evaluation, Joint, prismatic, revolute
from .errors import (
    AnalysisError,
    ArgumentError,
    DescriptionError,
    NullspaceError,
    OutputError,
    ResourceError,
    RtbError,
    UnsupportedArmError,
)
from .optimize import Optimum
from .study import Record, Study
from .sweep import COLUMNS as SWEEP_COLUMNS
from .sweep import design_grid, sweep

__version__: str = _native.__version__

__all__ = [
    "Arm",
    "Joint",
    "revolute",
    "prismatic",
    "Evaluation",
    "Study",
    "Record",
    "MAX_JOINTS",
    "sweep",
    "design_grid",
    "SWEEP_COLUMNS",
    "Optimum",
]
__all__ += errors.__all__
