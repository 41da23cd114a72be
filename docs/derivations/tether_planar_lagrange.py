#!/usr/bin/env python3
"""Derivation of the planar tethered-constellation equations (paper eqs. (1)-(8)) for N satellites.

Run:  python3 docs/derivations/tether_planar_lagrange.py
Needs python3-sympy (Debian). The C++ build and tests do NOT need it; this script documents
where the matrices in src/kosmodyn/models/tether_planar.cpp come from and checks them.

Model (paper §"Simplified model", assumptions 1-6): hub = rigid disc/sphere of inertia J and
radius r whose centre stays at the system CM (symmetry); N point satellites of mass m on
massless inextensible tethers of length l, attached at the hub rim at angles theta + theta_0k,
all tethers at angle theta_t + theta_0k with theta_0k = 2 pi (k-1)/N (paper eq. (2)-(3) with the
typo theta_0k = theta + ... corrected, digest §9.1).
"""
import sympy as sp

t = sp.symbols("t")
J, r, m, Fc, F, phi, Mth = sp.symbols("J r m F_c F phi M_theta", real=True)
l = sp.Function("l")(t)
th = sp.Function("theta")(t)
tt = sp.Function("theta_t")(t)
q = [l, th, tt]
qd = [sp.diff(v, t) for v in q]
qdd = [sp.diff(v, t, 2) for v in q]


def lagrange(N):
    """Equations of motion A qdd = B for N satellites, built from the full sum over k."""
    T = sp.Rational(1, 2) * J * qd[1] ** 2
    dW_terms = []  # virtual work coefficients (generalised forces) per coordinate
    Q = [0, 0, 0]
    for k in range(N):
        a0 = 2 * sp.pi * k / N
        x = r * sp.cos(th + a0) + l * sp.cos(tt + a0)
        y = r * sp.sin(th + a0) + l * sp.sin(tt + a0)
        T += sp.Rational(1, 2) * m * (sp.diff(x, t) ** 2 + sp.diff(y, t) ** 2)
        # thrust: magnitude F at angle phi from the tether direction, towards the spin (eq. (6))
        e_t = sp.Matrix([sp.cos(tt + a0), sp.sin(tt + a0)])
        e_n = sp.Matrix([-sp.sin(tt + a0), sp.cos(tt + a0)])
        Fk = F * (sp.cos(phi) * e_t + sp.sin(phi) * e_n)
        rk = sp.Matrix([x, y])
        # tether: force -Fc e_t on the satellite, +Fc e_t on the hub attachment point
        ak = sp.Matrix([r * sp.cos(th + a0), r * sp.sin(th + a0)])
        for i, qi in enumerate(q):
            Q[i] += (rk.diff(qi).T * (Fk - Fc * e_t))[0] + (ak.diff(qi).T * (Fc * e_t))[0]
    Q[1] += Mth
    Q = [sp.simplify(v) for v in Q]
    eqs = []
    for i in range(3):
        lhs = sp.diff(sp.diff(T, qd[i]), t) - sp.diff(T, q[i])
        eqs.append(sp.expand(lhs - Q[i]))
    A = sp.Matrix(3, 3, lambda i, j: sp.simplify(eqs[i].coeff(qdd[j])))
    rest = sp.Matrix([sp.simplify(eqs[i] - sum(A[i, j] * qdd[j] for j in range(3))) for i in range(3)])
    B = -rest  # A qdd = B
    return sp.simplify(T), A, B, Q


def claimed(N):
    """The closed forms used in the C++ model (docs/tether_planar.md), M = N m, delta = theta - theta_t."""
    M = N * m
    d = th - tt
    s, c = sp.sin(d), sp.cos(d)
    ld, thd, ttd = qd
    T = sp.Rational(1, 2) * J * thd**2 + M / 2 * (ld**2 + r**2 * thd**2 + l**2 * ttd**2
                                                   - 2 * r * ld * thd * s + 2 * r * l * thd * ttd * c)
    A = M * sp.Matrix([[1, -r * s, 0],
                       [-r * s, r**2 + J / M, l * r * c],
                       [0, l * r * c, l**2]])
    Ql = N * (F * sp.cos(phi) - Fc)
    Qth = N * F * r * sp.sin(phi - d) + Mth
    Qtt = N * F * l * sp.sin(phi)
    B = sp.Matrix([Ql + M * (r * thd**2 * c + l * ttd**2),
                   Qth - M * ttd * (2 * r * ld * c + l * r * ttd * s),
                   Qtt - M * l * (2 * ld * ttd - r * thd**2 * s)])
    H = J * thd + M * (r**2 * thd + l**2 * ttd + r * l * c * (thd + ttd) - r * ld * s)
    return T, A, B, (Ql, Qth, Qtt), H


def check(N):
    T, A, B, Q = lagrange(N)
    Tc, Ac, Bc, Qc, Hc = claimed(N)
    z = lambda e: sp.simplify(sp.expand_trig(sp.expand(e))) == 0
    ok = z(T - Tc)
    ok &= all(z(A[i, j] - Ac[i, j]) for i in range(3) for j in range(3))
    ok &= all(z(B[i] - Bc[i]) for i in range(3))
    ok &= all(z(Q[i] - Qc[i]) for i in range(3))
    # angular momentum H = p_theta + p_theta_t, dH/dt = Q_theta + Q_theta_t on solutions
    p = [sp.diff(T, v) for v in qd]
    ok &= z(p[1] + p[2] - Hc)
    print(f"N = {N}: Lagrange equations match the closed forms: {ok}")
    return ok


if __name__ == "__main__":
    Tc, Ac, Bc, Qc, Hc = claimed(sp.Symbol("N"))
    print("T =", Tc)
    print("A =", Ac)
    print("B =", Bc)
    print("Q =", Qc)
    print("H =", Hc)
    print("det A =", sp.factor(sp.simplify(Ac.det())))
    # Locked reel: l_dot = l_ddot = 0; row 1 then gives the reaction F_c.
    Fc_sol = sp.solve(sp.Eq((Ac * sp.Matrix([0, sp.Symbol("thdd"), sp.Symbol("ttdd")]))[0],
                            Bc[0].subs(qd[0], 0)), Fc)
    print("locked reel reaction F_c =", sp.simplify(Fc_sol[0].subs(qd[0], 0)))
    results = [check(N) for N in (2, 3, 4, 5)]
    if not all(results):
        raise SystemExit("MISMATCH")
