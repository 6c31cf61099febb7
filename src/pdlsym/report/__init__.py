"""Reports: the paper's claims recomputed (:mod:`.claims`), its figures (:mod:`.figures`) and the
reproduction report written by ``pdlsym reproduce`` (:mod:`.reproduce`).

The figures need matplotlib; import :mod:`pdlsym.report.figures` only when drawing.
"""
