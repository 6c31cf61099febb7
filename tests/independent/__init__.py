"""Independent reference solvers used to cross-check the symbolic derivation.

Nothing in this package imports ``pdlsym`` or ``pdlsym_derivation``.
"""
