#!/usr/bin/env python3
"""Generates the coefficient tables of Rendering/Core/HvrExactIntegral.cxx (needs mpmath).

    python3 scripts/gen_exact_integral_tables.py > Rendering/Core/HvrExactIntegralTables.inc

(HvrExactIntegral.cxx includes that file; the committed file is exactly the output, which
the test HybridVolume.Style.GeneratedTables checks by running this script: Debian's
python3-mpmath). Everything it prints is derived here from first principles (exact rationals for the
series, 50-digit mpmath for the special functions), and it checks what it prints:

1. The thin and moderate series (HvrExactIntegral.h, "Series"): with m = (a + b) / 2,
   e = (b - a) / 2 and s = 1/2 + y,
       W1 = exp(-m/2) G(m, e),
       G(m, e) = int_{-1/2}^{1/2} (1/2 + y)(m + 2 e y) exp(-m y + e (1/4 - y^2)) dy,
   expanded as sum_{p,q} g_pq m^p e^q (exact rationals: odd powers of y integrate to zero).
   The odd part in m is sinh(m/2) whatever e (asserted), so what is tabulated is the even
   part Ge = sum_q e^q P_q(m^2), truncated for m < M so that the dropped terms add up to
   less than 2^-57 W1, and the truncated W1 is checked against quadrature. Also the odd
   series of 2 sinh(m/2) and the Taylor polynomial of exp(-m/2) for the thin range.
2. Piecewise polynomials for erfcx(x) = exp(x^2) erfc(x) and Dawson's
   D(x) = exp(-x^2) int_0^x exp(t^2) dt on [0, 12): intervals of width 1/4, on each a
   polynomial in t = 4 x - (k + 1/2) in [-1/2, 1/2] (Chebyshev interpolation at 50 digits,
   converted to monomials), its error checked at 65 points per interval; D's first interval
   is its Maclaurin series instead (relative accuracy down to x = 0).
"""
from fractions import Fraction as Fr
from math import comb, factorial
import mpmath as mp

mp.mp.dps = 50
TOL = mp.mpf(2) ** -57


def yint(p):
    """int_{-1/2}^{1/2} y^p dy."""
    return Fr(0) if p % 2 else Fr(1, 2**p * (p + 1))


def g_coefficients(n):
    """g_pq for p + q <= n (exact)."""
    c = {}
    for i in range(n + 1):  # exp(-m y): (-m)^i y^i / i!
        for j in range(n + 1 - i):  # exp(e (1/4 - y^2)): e^j (1/4 - y^2)^j / j!
            base = Fr((-1) ** i, factorial(i) * factorial(j))
            for k in range(j + 1):
                ck = base * comb(j, k) * Fr(1, 4 ** (j - k)) * (-1) ** k  # y^(2k)
                pw = i + 2 * k
                # (1/2 + y)(m + 2 e y) = m/2 + (m + e) y + 2 e y^2
                for (dm, de), f, dy in (((1, 0), Fr(1, 2), 0), ((1, 0), Fr(1), 1),
                                        ((0, 1), Fr(1), 1), ((0, 1), Fr(2), 2)):
                    v = ck * f * yint(pw + dy)
                    if v:
                        key = (i + dm, j + de)
                        c[key] = c.get(key, Fr(0)) + v
    return c


def w1_exact(m, e):
    a, d = m - e, 2 * e
    return mp.quad(lambda s: s * (a + d * s) * mp.exp(-(a * s + d * s * s / 2)), [0, 1])


def truncate(c, M):
    """Per power q of e, the number of powers of m to keep, so that the dropped terms sum
    to less than TOL * min_e W1(M, e)."""
    w1min = min(w1_exact(mp.mpf(M), mp.mpf(M) * t) for t in (-1, -0.5, 0, 0.5, 1))
    terms = sorted(c.items(), key=lambda kv: abs(kv[1]) * M ** sum(kv[0]))
    dropped, budget, drop = mp.mpf(0), TOL * w1min, set()
    for key, v in terms:
        mag = abs(mp.mpf(v.numerator) / v.denominator) * mp.mpf(M) ** sum(key)
        if dropped + mag > budget:
            break
        dropped += mag
        drop.add(key)
    keep = [k for k in c if k not in drop and c[k] != 0]
    qmax = max(q for p, q in keep)
    rows = []
    for q in range(qmax + 1):
        ps = [p for p, qq in keep if qq == q]
        pmax = max(ps)
        rows.append([c.get((p, q), Fr(0)) for p in range(pmax + 1)])
    return rows


def eval_rows(rows, m, e):
    r = mp.mpf(0)
    for q in reversed(range(len(rows))):
        s = mp.mpf(0)
        for v in reversed(rows[q]):
            s = s * m + mp.mpf(v.numerator) / v.denominator
        r = r * e + s
    return r


def dbl(x):
    return repr(float(x))


def emit_rows(name, rows, comment):
    print(f"// {comment}")
    for q, row in enumerate(rows):
        vals = ", ".join(dbl(mp.mpf(v.numerator) / v.denominator) for v in row)
        print(f"constexpr double {name}{q}[] = {{ {vals} }};")


def emit_series():
    c = g_coefficients(24)
    # G(m, e) - G(-m, e) = 2 sinh(m/2) (W0 + W1 = 1 - T), so the odd part of G in m is
    # sinh(m/2) for every e and the rest is even in m: G = sinh(m/2) + Ge(m^2, e).
    for (p, q), v in c.items():
        if p % 2:
            want = Fr(1, 2**p * factorial(p)) if q == 0 else Fr(0)
            assert v == want, (p, q, v, want)
    even = {(p, q): v for (p, q), v in c.items() if p % 2 == 0}
    for name, sname, M in (("kThinG", "kThinS", mp.mpf(1) / 32),
                           ("kModG", "kModS", mp.mpf(1) / 2)):
        rows = truncate(even, M)
        rows = [[v for p, v in enumerate(r) if p % 2 == 0] for r in rows]  # in mu = m^2
        # 2 sinh(m/2) = m sum_k m^(2k) / (4^k (2k+1)!)
        k, s = 0, []
        while Fr(1, 4**k * factorial(2 * k + 1)) * M ** (2 * k) >= TOL / 8:
            s.append(Fr(1, 4**k * factorial(2 * k + 1)))
            k += 1
        worst = 0
        for mm in (M, M / 2, M / 8):
            for t in (-1, -0.75, -0.5, -0.25, 0, 0.25, 0.5, 0.75, 1):
                e = mm * t
                sv = mm * sum(mp.mpf(v.numerator) / v.denominator * mm ** (2 * i)
                              for i, v in enumerate(s))
                approx = mp.exp(-mm / 2) * (sv / 2 + eval_rows(rows, mm * mm, e))
                worst = max(worst, abs(approx / w1_exact(mm, e) - 1))
        count = sum(len(r) for r in rows)
        print(f"// 2 sinh(m/2) / m as a polynomial in m^2, m < {float(M)}")
        print(f"constexpr double {sname}[] = {{ "
              + ", ".join(dbl(mp.mpf(v.numerator) / v.denominator) for v in s) + " };")
        emit_rows(name, rows, f"Ge(m^2, e) = sum_q e^q P_q(m^2) for m < {float(M)}: {count} "
                  f"coefficients; W1 with these: truncation error {float(worst):.2g} relative")
    M, k, coef = mp.mpf(1) / 32, 0, []
    while True:
        v = Fr((-1) ** k, 2**k * factorial(k))
        if abs(v) * M**k < TOL / 8:
            break
        coef.append(v)
        k += 1
    vals = ", ".join(dbl(mp.mpf(v.numerator) / v.denominator) for v in coef)
    print("// exp(-m/2) as a polynomial in m for m < 1/32")
    print(f"constexpr double kThinH[] = {{ {vals} }};")


def erfcx(x):
    return mp.exp(x * x) * mp.erfc(x)


def dawson(x):
    return mp.sqrt(mp.pi) / 2 * mp.exp(-x * x) * mp.erfi(x)


def cheb_to_monomial(f, lo, hi, n):
    """Interpolates f at n + 1 Chebyshev points of [lo, hi]; returns the monomial
    coefficients in t = (x - (lo + hi) / 2) / (hi - lo), t in [-1/2, 1/2]."""
    ts = [mp.cos(mp.pi * (k + mp.mpf(1) / 2) / (n + 1)) / 2 for k in range(n + 1)]
    xs = [(lo + hi) / 2 + (hi - lo) * t for t in ts]
    A = mp.matrix([[t**j for j in range(n + 1)] for t in ts])
    y = mp.matrix([f(x) for x in xs])
    return list(mp.lu_solve(A, y))


def emit_table(name, f, n, first):
    width, count = mp.mpf(1) / 4, 48
    rows, worst = [], 0
    for k in range(first, count):
        lo, hi = k * width, (k + 1) * width
        coef = cheb_to_monomial(f, lo, hi, n)
        cd = [mp.mpf(float(v)) for v in coef]
        for i in range(65):
            t = mp.mpf(i) / 64 - mp.mpf(1) / 2
            x = (lo + hi) / 2 + width * t
            p = mp.mpf(0)
            for v in reversed(cd):
                p = p * t + v
            ref = f(x)
            worst = max(worst, abs(p - ref) / abs(ref))
        rows.append(cd)
    print(f"// {name}[k - {first}]: [k/4, (k+1)/4) for k = {first}..47, degree {n} in "
          f"t = 4 x - (k + 1/2); max error {float(worst):.2g} relative with the coefficients "
          "rounded to double (exact evaluation)")
    print(f"constexpr double {name}[{count - first}][{n + 1}] = {{")
    for r in rows:
        print("  { " + ", ".join(dbl(v) for v in r) + " },")
    print("};")


def emit_dawson_series():
    """D(x) = sum_n (-2)^n x^(2n+1) / (2n+1)!! for x < 1/4, truncated below 2^-57 D."""
    coef, n = [], 0
    while True:
        v = Fr((-2) ** n, 1)
        for k in range(1, 2 * n + 2, 2):
            v /= k
        if abs(v) * Fr(1, 16) ** n < Fr(1, 2**57) / 2:
            break
        coef.append(v)
        n += 1
    worst = 0
    for i in range(1, 65):
        x = mp.mpf(i) / 256
        p = x * sum(mp.mpf(float(v)) * x ** (2 * j) for j, v in enumerate(coef))
        worst = max(worst, abs(p / dawson(x) - 1))
    print(f"// D(x) / x as a polynomial in x^2 for x < 1/4: max error {float(worst):.2g} relative")
    print("constexpr double kDawsonSeries[] = { "
          + ", ".join(dbl(mp.mpf(v.numerator) / v.denominator) for v in coef) + " };")


if __name__ == "__main__":
    import sys
    what = sys.argv[1:] or ["series", "tables"]
    print("// ---- generated by scripts/gen_exact_integral_tables.py: do not edit ----")
    if "series" in what:
        emit_series()
    if "tables" in what:
        emit_table("kErfcxTable", erfcx, 12, 0)
        emit_table("kDawsonTable", dawson, 12, 1)
        emit_dawson_series()
    print("// ---- end of generated tables ----")
