"""The ligament on compliant alveolar bone (spec ``outer = "bone"``): defaults of the layer.

A bone module (``OUTER = "bone"``, e.g. the built-in spec ``bone``) gives the Laplace-domain
unit field W(r; beta), S(r; beta) of the two-layer wall, beta = E0 (1 - K*(p)) / E_bone:

    u*(r, p) / h = (u0*(p) / h) W(r; beta(p)),
    sigma*(r, p) / E0 = (1 - K*(p)) (u0*(p) / h) S(r; beta(p))     (both layers)

The p-dependence is not separated from r: this is the engine's coupled transfer
(:class:`pdlsym.transfer.Coupled`, inverted by :mod:`pdlsym.engine`).  Instead of the factors T_k(t), G_k(t) of :mod:`pdlsym.timefactors`
the whole transform is evaluated at every radius on the plan's nodes (the radii as leading
axes) and inverted by the same contraction, with the same load pieces (t = t_i itself by the
initial-value theorem, p -> oo: 1 - K* -> R(0+)).

Under a :class:`pdlsym.forces.Force` the root is in quasi-static equilibrium with the wall,
u0*(p) = F*(p) / k*(p), k*(p) = -E0 (1 - K*(p)) F_S(b; beta(p)) / h with F_S the reaction
factor of the unit stresses at the root (:func:`pdlsym.quantities.reaction_force_factor`):
springs in series, ligament and bone; k*(p) is not k_el (1 - K*) any more.
"""

from __future__ import annotations

__all__ = ["BONE_THICKNESS", "E_BONE", "NU_BONE"]

#: Young's modulus of alveolar (cortical) bone, Pa: 10-20 GPa (Rho, Ashman & Turner, J. Biomech.
#: 26 (1993) 111-119; the PDL finite-element literature uses 13.7 GPa, e.g. Dorow et al.,
#: J. Orofac. Orthop. 63 (2002) 94-104)
E_BONE = 15e9
#: Poisson's ratio of bone (Rho, Ashman & Turner 1993: ~0.3)
NU_BONE = 0.3
#: thickness of the bone layer b2 - b1, m (issue 13: a 2 mm layer)
BONE_THICKNESS = 2e-3
