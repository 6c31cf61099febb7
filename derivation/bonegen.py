"""Render context of a spec with ``outer = "bone"`` (template ``bone.py.jinja``).

The two-layer solution of :mod:`.bone` is printed as small reusable blocks: the Cramer
inverse of the basis matrix (4 x 4, the same expressions for both layers: the bone's is the
ligament's with nu -> nu_b, (b, b1) -> (b1, b2)), the basis (2.12) and its elastic stresses as
functions of r and eta = 1/2 - nu, and the interface solve for y = X/beta, symbolic in beta.
The generated ``fields`` combines them as the derivation does (docs/evaluation.md).
"""

from __future__ import annotations

from . import symbols as S
from .bone import KB, T0, TAB, Y, derive_bone
from .boundary import boundary_data, inverse_matrix
from .codegen import (
    ETA,
    L1,
    MODEL_TEMPLATES,
    _basis_desc,
    _block,
    _helper,
    _stable,
    header_context,
    output_hash,
)
from .spec import Spec
from .stresses import COMPONENTS, stress_amplitudes

#: the template of a bone module (with the macros of the rigid-wall template)
BONE_TEMPLATES = ("bone.py.jinja", MODEL_TEMPLATES[1])


def context(spec: Spec) -> dict:
    B = derive_bone(spec)
    hom = B.homogeneous
    order = [S.r, ETA, L1, S.b, S.b1, S.beta, *T0, *TAB, *KB]
    inv = inverse_matrix(hom)
    inames = [f"M{i + 1}_{j + 1}" for i in range(4) for j in range(4)]
    inverse = _helper(
        "_inverse",
        "Inverse of the basis matrix of (2.12) at the radii b (rows u, v) and b1 (rows u, v).",
        [
            _block(
                [
                    "Cramer's rule (step 7): column j gives the constants of unit data j",
                    "(u(b), v(b), u(b1), v(b1)); for the bone call with (eta_b, L2, b1, b2)",
                ],
                "_m",
                inames,
                [_stable(inv[i][j]) for i in range(4) for j in range(4)],
            )
        ],
        "(" + ", ".join("(" + ", ".join(inames[4 * i : 4 * i + 4]) + ")" for i in range(4)) + ")",
        "the 4 x 4 inverse, row i = constant i, column j = unit datum j",
        order,
    )
    comps = [bf.components() for bf in hom.basis]
    bnames = [f"phi{k + 1}_{c}" for k in range(4) for c in ("u", "v")]
    basis = _helper(
        "_basis",
        "Basis functions phi_k = (u, v) of the general solution (2.12).",
        [
            _block(
                ["basis of (2.12); the characteristic roots do not depend on nu"],
                "_b",
                bnames,
                [_stable(c) for pair in comps for c in pair],
            )
        ],
        "(" + ", ".join(f"({bnames[2 * k]}, {bnames[2 * k + 1]})" for k in range(4)) + ")",
        "((phi1_u, phi1_v), ..., (phi4_u, phi4_v))",
        order,
    )
    snames = [f"s{k + 1}_{c}" for k in range(4) for c in COMPONENTS]
    sexprs = []
    for u, v in comps:
        amp = stress_amplitudes(u, v, spec.harmonic, spec.plane)
        sexprs.extend(_stable(amp[c]) for c in COMPONENTS)
    bstress = _helper(
        "_basis_stress",
        "Elastic stresses per unit modulus of the basis functions: Hooke's law (2.1), (2.2).",
        [
            _block(
                [f"stresses (rr, pp, rp, zz) / E of each phi_k, plane {spec.plane}"],
                "_s",
                snames,
                sexprs,
            )
        ],
        "(" + ", ".join("(" + ", ".join(snames[4 * k : 4 * k + 4]) + ")" for k in range(4)) + ")",
        "per basis function k the stresses (rr, pp, rp, zz) / E",
        order,
    )
    ynames = [str(s_) for s_ in Y]
    interface = _helper(
        "_interface",
        "Interface displacement over beta at r = b1: (K - beta T) y = t0 (module :mod:`.bone`).",
        [
            _block(
                [
                    "beta (t0 + T X) = K X, X = beta y: traction continuity at b1 with the bone",
                    "clamped at b2 (K) and the ligament's tractions t0 (rigid field), T (unit fields)",
                ],
                "_y",
                ynames,
                list(B.blocks[Y]),
            )
        ],
        ", ".join(ynames),
        "y1, y2: u(b1)/beta, v(b1)/beta per unit root displacement",
        order,
    )
    ctx = {
        **header_context(spec, BONE_TEMPLATES[0]),
        "helpers": [inverse, basis, bstress, interface],
        "boundary_data": ", ".join(repr(float(x)) for x in boundary_data(spec.boundary)),
        "basis_desc": _basis_desc(_Basis(hom)),
        "inverse_args": inverse["args"],
        "basis_args": basis["args"],
        "stress_args": bstress["args"],
        "interface_args": interface["args"],
    }
    ctx["input_hash"] = output_hash(templates=BONE_TEMPLATES, context=ctx)
    return ctx


class _Basis:
    """Adapter: :func:`.codegen._basis_desc` reads ``d.homogeneous.basis``."""

    def __init__(self, hom) -> None:
        self.homogeneous = hom
