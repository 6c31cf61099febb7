"""pdlsym_derivation — the SymPy layer of pdlsym.

Rederives the model of Bosiakov, Mikhasev & Rogosin (viscoelastic periodontal ligament
around a rigid root translated by u0) step by step, from the constitutive law (2.1) to the
stresses, and hands the results to the code generator.  Pipeline:

    spec  ->  derivation steps (this package)  ->  printer/templates  ->  generated/  ->  runtime
"""

from pdlsym._extras import require as _require

_require("derive", "pdlsym_derivation (the SymPy layer)")
