"""pdlsym: the viscoelastic periodontal-ligament model of Bosiakov, Mikhasev & Rogosin,
rederived with SymPy, generated as NumPy code, and evaluated in the time domain.

>>> from pdlsym import Model, Step
>>> m = Model.paper()
>>> s = m.stress(m.b, 0.0, [0.0, 3600.0], Step(18.15e-6 * m.h))
"""

from ._validate import ParameterError
from .kernels import Elastic, Kernel, Prony, Rabotnov
from .loads import History, Load, Ramp, Step, Superposition
from .model import DEFAULT_B, DisplacementField, Model, StressField
from .validity import ExpansionWarning

__all__ = [
    "DEFAULT_B",
    "DisplacementField",
    "Elastic",
    "ExpansionWarning",
    "History",
    "Kernel",
    "Load",
    "Model",
    "ParameterError",
    "Prony",
    "Rabotnov",
    "Ramp",
    "Step",
    "StressField",
    "Superposition",
]
__version__ = "0.1.0"
