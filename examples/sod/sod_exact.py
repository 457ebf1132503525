#!/usr/bin/env python3
"""Exact solution of the Riemann problem for an ideal gas (Toro 2009, ch. 4), pure Python.

    from sod_exact import riemann
    rho, v, p = riemann(x, t, left=(1.0, 0.0, 1.0), right=(0.125, 0.0, 0.1), gamma=1.4, x0=0.0)

`left`/`right` are (rho, v, p). Used by test_examples.py, plot_sod.py and the report.
"""
import math


def _f(p, rho, pk, ck, gamma):
    """Toro's f_K(p) and its derivative: velocity change across the wave of state K."""
    if p > pk:    # shock
        A = 2.0 / ((gamma + 1.0) * rho)
        B = (gamma - 1.0) / (gamma + 1.0) * pk
        sq = math.sqrt(A / (p + B))
        return (p - pk) * sq, sq * (1.0 - 0.5 * (p - pk) / (B + p))
    # rarefaction
    e = (gamma - 1.0) / (2.0 * gamma)
    return (2.0 * ck / (gamma - 1.0) * ((p / pk) ** e - 1.0),
            1.0 / (rho * ck) * (p / pk) ** (-(gamma + 1.0) / (2.0 * gamma)))


def star_state(left, right, gamma):
    rl, ul, pl = left
    rr, ur, pr = right
    cl, cr = math.sqrt(gamma * pl / rl), math.sqrt(gamma * pr / rr)
    p = max(1e-12, 0.5 * (pl + pr))
    for _ in range(100):
        fl, dfl = _f(p, rl, pl, cl, gamma)
        fr, dfr = _f(p, rr, pr, cr, gamma)
        dp = (fl + fr + ur - ul) / (dfl + dfr)
        pn = max(1e-14, p - dp)
        if abs(pn - p) < 1e-14 * (pn + p):
            p = pn
            break
        p = pn
    fl, _ = _f(p, rl, pl, cl, gamma)
    fr, _ = _f(p, rr, pr, cr, gamma)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


def riemann(x, t, left, right, gamma=1.4, x0=0.0):
    """(rho, v, p) at position x and time t > 0 for the initial discontinuity at x0."""
    rl, ul, pl = left
    rr, ur, pr = right
    cl, cr = math.sqrt(gamma * pl / rl), math.sqrt(gamma * pr / rr)
    ps, us = star_state(left, right, gamma)
    s = (x - x0) / t
    g1, g2 = (gamma - 1.0) / (gamma + 1.0), 2.0 / (gamma + 1.0)
    if s <= us:    # left of the contact
        if ps > pl:    # left shock
            sl = ul - cl * math.sqrt((gamma + 1) / (2 * gamma) * ps / pl + (gamma - 1) / (2 * gamma))
            if s <= sl:
                return rl, ul, pl
            return rl * (ps / pl + g1) / (g1 * ps / pl + 1.0), us, ps
        csl = cl * (ps / pl) ** ((gamma - 1) / (2 * gamma))
        if s <= ul - cl:
            return rl, ul, pl
        if s >= us - csl:
            return rl * (ps / pl) ** (1.0 / gamma), us, ps
        c = g2 * (cl + 0.5 * (gamma - 1) * (ul - s))
        v = g2 * (cl + 0.5 * (gamma - 1) * ul + s)
        rho = rl * (c / cl) ** (2.0 / (gamma - 1))
        return rho, v, pl * (c / cl) ** (2 * gamma / (gamma - 1))
    if ps > pr:    # right shock
        sr = ur + cr * math.sqrt((gamma + 1) / (2 * gamma) * ps / pr + (gamma - 1) / (2 * gamma))
        if s >= sr:
            return rr, ur, pr
        return rr * (ps / pr + g1) / (g1 * ps / pr + 1.0), us, ps
    csr = cr * (ps / pr) ** ((gamma - 1) / (2 * gamma))
    if s >= ur + cr:
        return rr, ur, pr
    if s <= us + csr:
        return rr * (ps / pr) ** (1.0 / gamma), us, ps
    c = g2 * (cr - 0.5 * (gamma - 1) * (ur - s))
    v = g2 * (-cr + 0.5 * (gamma - 1) * ur + s)
    rho = rr * (c / cr) ** (2.0 / (gamma - 1))
    return rho, v, pr * (c / cr) ** (2 * gamma / (gamma - 1))


if __name__ == "__main__":
    # Sod: p* = 0.30313, u* = 0.92745 (Toro table 4.2)
    ps, us = star_state((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 1.4)
    print(f"p* = {ps:.5f}  u* = {us:.5f}")
    assert abs(ps - 0.30313) < 1e-5 and abs(us - 0.92745) < 1e-5
