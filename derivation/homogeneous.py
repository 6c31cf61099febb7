"""Step 5, (2.12): general solution of the Euler-type system C (u, v) = 0.

C_ij r^k = r^(k-2) M_ij(k), so (u, v) = w r^k solves the system when det M(k) = 0: the
characteristic polynomial.  A root of multiplicity m contributes m solutions
r^k (w_j ln^j r + ... + w_0), a Jordan chain.  Normalisation (chosen to reproduce the
paper's basis when it is right): vectors are polynomial in nu with no common factor, the first
nonzero component positive at nu = 0; in a chain the top vector is the pure null vector and the
lower vectors are orthogonal to it; basis ordered by |k| descending, k > 0 first, and within a
chain by the log power descending.  When a root's null space has the dimension of its
multiplicity (harmonic 0, where the radial and torsional equations decouple) it contributes
that many pure powers r^k w instead of a chain.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import symbols as S

k_ = sp.Symbol("k")
L_ = sp.Symbol("L")  # stands for ln r while collecting powers of the logarithm


@dataclass(frozen=True)
class BasisFunction:
    """One solution r^k * sum_j vecs[j] ln^j r (vecs[j] = (u-part, v-part))."""

    exponent: sp.Expr
    vecs: tuple[tuple[sp.Expr, sp.Expr], ...]

    @property
    def log_power(self) -> int:
        return len(self.vecs) - 1

    def components(self, rad: sp.Expr = S.r) -> tuple[sp.Expr, sp.Expr]:
        lg = sp.log(rad)
        return tuple(  # type: ignore[return-value]
            sum(rad**self.exponent * lg**j * vec[i] for j, vec in enumerate(self.vecs))
            for i in range(2)
        )


@dataclass(frozen=True)
class HomogeneousSolution:
    M: sp.Matrix  # M(k)
    charpoly: sp.Expr  # det M(k), factored
    roots: dict  # root -> multiplicity
    basis: tuple[BasisFunction, ...]

    def general(self, order: int = 0) -> tuple[sp.Expr, sp.Expr]:
        """u, v = sum_k c_{order,k} phi_k(r) -- (2.12) for order 0."""
        comps = [bf.components() for bf in self.basis]
        return tuple(  # type: ignore[return-value]
            sum(S.c(order, j + 1) * comps[j][i] for j in range(len(comps))) for i in range(2)
        )


def apply_C(C, X: tuple[sp.Expr, sp.Expr]) -> tuple[sp.Expr, sp.Expr]:
    return tuple(C[i][0](X[0]) + C[i][1](X[1]) for i in range(2))  # type: ignore[return-value]


def euler_matrix(C) -> sp.Matrix:
    M = sp.zeros(2, 2)
    for i in range(2):
        for j in range(2):
            M[i, j] = sp.simplify(sp.powsimp(C[i][j](S.r**k_) * S.r ** (2 - k_), force=True))
            if M[i, j].has(S.r):
                raise AssertionError(f"C{i + 1}{j + 1} is not of Euler type: {M[i, j]}")
    return M


def log_coefficients(expr: sp.Expr, exponent: sp.Expr) -> sp.Poly:
    """expr = r^(exponent) * P(ln r): return P as a polynomial in L."""
    e = sp.expand(sp.powsimp(sp.expand(expr * S.r ** (-exponent)), force=True))
    e = sp.expand(e.subs(sp.log(S.r), L_))
    if e.has(S.r):  # r hidden in unexpanded denominators such as 1/(2 r^2 (nu - 1))
        e = sp.expand(sp.cancel(e))
    if e.has(S.r):
        raise AssertionError(f"not of the form r^{exponent} P(ln r): {expr}")
    return sp.Poly(e, L_)


def normalise(vec) -> tuple[sp.Expr, sp.Expr]:
    vec = [sp.factor(sp.together(x)) for x in vec]
    dens = [sp.denom(x) for x in vec]
    lcm = sp.lcm(dens[0], dens[1])
    vec = [sp.expand(sp.cancel(x * lcm)) for x in vec]
    g = sp.gcd(vec[0], vec[1])
    vec = [sp.expand(sp.cancel(x / g)) for x in vec]
    first = next(x for x in vec if x != 0)
    if first.subs(S.nu, 0) < 0 or (first.subs(S.nu, 0) == 0 and sp.Poly(first, S.nu).LC() < 0):
        vec = [-x for x in vec]
    return vec[0], vec[1]


def homogeneous_solution(C) -> HomogeneousSolution:
    """Step 5: characteristic polynomial, roots, Jordan chains -> the basis of (2.12)."""
    M = euler_matrix(C)
    cp = sp.factor(M.det())
    roots = sp.roots(sp.Poly(sp.numer(sp.together(cp)), k_))
    if sum(roots.values()) != 4 or any(sp.simplify(rt).has(S.nu) for rt in roots):
        raise AssertionError(f"unexpected characteristic roots {roots}")
    order = sorted(roots, key=lambda x: (-abs(x), -x))
    basis: list[BasisFunction] = []
    for root in order:
        m = roots[root]
        Mk = M.subs(k_, root)
        null = Mk.nullspace()
        if len(null) == m and m > 1:
            # decoupled rows (harmonic 0: radial and torsional parts): m independent pure
            # power solutions r^k w, no Jordan chain; the null vectors in SymPy's order
            basis.extend(BasisFunction(root, (normalise(w),)) for w in null)
            continue
        if len(null) != 1:
            raise NotImplementedError(f"root {root}: {len(null)}-dimensional null space")
        w0 = normalise(null[0])
        chain = [BasisFunction(root, (w0,))]
        for j in range(1, m):
            unk = [sp.Symbol(f"a{i}_{q}") for i in range(j) for q in range(2)]
            vecs = [(unk[2 * i], unk[2 * i + 1]) for i in range(j)] + [w0]
            X = BasisFunction(root, tuple(vecs)).components()
            CX = apply_C(C, X)
            eqs = []
            for comp in CX:
                eqs.extend(log_coefficients(comp, root - 2).all_coeffs())
            eqs.extend(sp.expand(vecs[i][0] * w0[0] + vecs[i][1] * w0[1]) for i in range(j))
            sol = sp.solve(eqs, unk, dict=True)
            if len(sol) != 1:
                raise AssertionError(f"Jordan chain at root {root}, power {j}: {sol}")
            vecs = [tuple(sp.factor(sp.sympify(x).subs(sol[0])) for x in vec) for vec in vecs]
            chain.append(BasisFunction(root, tuple(vecs)))  # type: ignore[arg-type]
        basis.extend(reversed(chain))  # highest log power first
    return HomogeneousSolution(M=M, charpoly=cp, roots=roots, basis=tuple(basis))
