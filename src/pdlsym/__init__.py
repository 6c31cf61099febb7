"""pdlsym: the viscoelastic periodontal-ligament model of Bosiakov, Mikhasev & Rogosin,
rederived with SymPy, generated as NumPy code, and evaluated in the time domain.

>>> from pdlsym import Model, Step
>>> m = Model.paper()
>>> s = m.stress(m.b, 0.0, [0.0, 3600.0], Step(18.15e-6 * m.h))
"""

#: the package version, single source (pyproject.toml reads it: [tool.setuptools.dynamic])
__version__ = "0.1.0"

from ._validate import ParameterError
from .body import ToothBody
from .forces import Force
from .kernels import Elastic, Kernel, Prony, Rabotnov
from .loads import History, Load, Ramp, Step, Superposition
from .model import DEFAULT_B, DisplacementField, Model, StressField
from .root import Root
from .tooth import CrownForce, Tooth
from .tooth3d import Tooth3D
from .validity import ExpansionWarning

__all__ = [
    "__version__",
    "DEFAULT_B",
    "CrownForce",
    "DisplacementField",
    "Elastic",
    "ExpansionWarning",
    "Force",
    "History",
    "Kernel",
    "Load",
    "Model",
    "ParameterError",
    "Prony",
    "Rabotnov",
    "Ramp",
    "Root",
    "Step",
    "StressField",
    "Superposition",
    "Tooth",
    "Tooth3D",
    "ToothBody",
    "fit_curves",
    "fit_kernel",
    "prony",
]


def __getattr__(name):
    # lazy: fitting and Prony export import scipy.optimize, which plain evaluation does not need
    if name == "fit_kernel":
        from .fit import fit_kernel

        return fit_kernel
    if name == "fit_curves":
        from .fit import fit_curves

        return fit_curves
    if name == "prony":
        from .prony_export import prony

        return prony
    raise AttributeError(f"module 'pdlsym' has no attribute {name!r}")
