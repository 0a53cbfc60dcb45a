// The closed-form integral of one ray piece for the emission-absorption model (the renderer's
// "exact" integration mode).
//
// A piece of world length L runs from s = 0 (front) to s = 1 (back), s = t / L, with the
// attenuation and the colour linear along it. The inputs are the optical depths of its ends,
//   a = tau0 L >= 0,  b = tau1 L >= 0           (tau(s) L = a + (b - a) s),
// so the optical depth from the front to s and the transmittance are
//   q(s) = a s + (b - a) s^2 / 2,   T(s) = exp(-q(s)),   T = T(1) = exp(-m),  m = (a + b) / 2,
// and with c(s) = c0 + (c1 - c0) s (emission c tau: the integral premultiplies)
//   alpha = 1 - T
//   C     = int_0^1 c(s) q'(s) exp(-q(s)) ds = c0 (1 - Psi) + c1 (Psi - T) = c0 W0 + c1 W1,
//   Psi   = int_0^1 T(s) ds = int_0^1 exp(-a s - (b - a) s^2 / 2) ds   (average transmittance).
// Derivation: q'(s) exp(-q(s)) = -dT/ds, so integrating by parts
//   C = [-c T]_0^1 + int_0^1 c'(s) T(s) ds = c0 - c1 T + (c1 - c0) Psi.
// The weights W0 = 1 - Psi = int (1 - s) q' e^-q ds and W1 = Psi - T = int s q' e^-q ds are
// both >= 0 and add up to alpha; they obey W1 <= 2 W0 for every linear tau >= 0 (for
// g(s) = 1 - 3s/2 every partial integral int_0^x g (a + (b-a) s) ds is >= 0, and e^-q
// decreases). The colour is returned as
//   C = alpha c0 + W1 (c1 - c0),
// exactly c alpha for a constant colour, and for colours >= 0 within 5 roundings of
// c0 W0 + c1 W1 (the one subtraction loses at most a factor 3, by W1 <= 2 W0).
//
// Additivity: cutting a piece at s = f into [0, f] (depths f a, f tau_f) and [f, 1] (depths
// (1 - f) tau_f, (1 - f) b, tau_f = a + (b - a) f, colour c(f) at the cut) and compositing front
// to back, C = C1 + T1 C2 and T = T1 T2, gives the whole piece exactly (the integral is over
// the same functions), so a segment cut by a rank or tile boundary integrates to the same value
// up to rounding (tested with up to 64 parts, across the regimes).
//
// How it is evaluated (ComputePieceWeights), by m = (a + b) / 2 and e = (b - a) / 2, |e| <= m:
//
// * Series, m < 1/2. With s = 1/2 + y, q = m/2 + m y - e (1/4 - y^2), so
//     T = h^2,  alpha = h 2 sinh(m/2),  W1 = h G(m, e),  h = exp(-m/2),
//     G = int_{-1/2}^{1/2} (1/2 + y)(m + 2 e y) exp(-m y + e (1/4 - y^2)) dy.
//   G(m, e) - G(-m, e) = 2 sinh(m/2) (y -> -y turns W1 into W0, and W0 + W1 = alpha), so
//   G = sinh(m/2) + Ge(m^2, e) with Ge = sum_q e^q P_q(m^2) a double series of exact rational
//   coefficients (odd powers of y integrate to zero). No cancellation to speak of: |Ge| is
//   below sinh(m/2) / 2 (Ge ~ e/6 - m^2/12, |e| <= m < 1/2) and each polynomial's terms
//   fall off fast, so the results are good to ~1 ulp. Two truncations (the dropped terms add
//   up to less than 2^-57 W1; scripts/gen_exact_integral_tables.py derives and checks them):
//     thin,     m < 1/32: h, 2 sinh(m/2) and Ge as polynomials (8 + 4 + 21 coefficients), no
//               library call: the common case of a renderer's pieces;
//     moderate, m < 1/2:  h = exp(-m/2), 7 + 47 coefficients.
// * Closed forms, m >= 1/2. T = exp(-m) corrected by the rounding of a + b (T's condition
//   number is m; Knuth's TwoSum recovers a + b exactly), alpha = 1 - T (exact subtraction or
//   one rounding of a result >= 0.39), W1 = Psi - T with
//     b > a (tau increasing), d = b - a, u = tau L / sqrt(2 d), u1^2 - u0^2 = m:
//       Psi = sqrt(2/d) int_{u0}^{u1} e^(u0^2 - u^2) du
//           = sqrt(pi / (2 d)) [erfcx(u0) - T erfcx(u1)],   u0 = a / sqrt(2d), u1 = b / sqrt(2d);
//     b < a (tau decreasing), w = a - b, v = tau L / sqrt(2 w), v0^2 - v1^2 = m:
//       Psi = sqrt(2/w) int_{v1}^{v0} e^(v^2 - v0^2) dv
//           = sqrt(2 / w) [D(v0) - T D(v1)],                v0 = a / sqrt(2w), v1 = b / sqrt(2w);
//     b = a: Psi = alpha / m.
//   Nearly constant tau (|d| << a^2) is the formulas' removable singularity only in
//   appearance: u0, u1 grow like 1/sqrt(|d|) (beyond 12, i.e. for |d| < a^2/288, erfcx and D
//   come from their asymptotic series), sqrt(pi / (2d)) erfcx(u0) = (1/a)(1 - d/a^2 + ...),
//   and the result is formed from terms of size ~1/m: the large 1/sqrt(2d) only multiplies
//   the small erfcx(u0) ~ 1/(sqrt(pi) u0), nothing cancels that did not cancel at d = 0. Only
//   d = 0 exactly needs its own case (tested for b = a (1 +- eps), eps down to 1e-16). The rounding
//   error is amplified by the bracket's cancellation (~1/alpha) and by W1 = Psi - T (~Psi/W1): both
//   small for m >= 1/2, which is why the series take over below (at m = 1/32 the product would be
//   ~2/m^2 = 2000 ulps). Opaque pieces: T underflows to 0 beyond m = 745, T erfcx(u1) -> 0, and Psi
//   -> sqrt(pi / (2d)) erfcx(u0), i.e. about 1/a (a >> 1) or sqrt(pi / (2b)) (a = 0); erfcx and D
//   are <= 1 and their series use 1/x, so nothing overflows or turns into NaN, up to a, b =
//   DBL_MAX.
// * erfcx(x) = exp(x^2) erfc(x) and Dawson's D(x) = exp(-x^2) int_0^x exp(t^2) dt, x >= 0:
//   on [0, 12) degree-12 polynomials on intervals of width 1/4 (Chebyshev interpolants at 50
//   digits, generated), D below 1/4 by its Maclaurin series; from 12 on the asymptotic series
//   (1/(sqrt(pi) x)) sum (-1)^n (2n-1)!! / (2x^2)^n and (1/(2x)) sum (2n-1)!! / (2x^2)^n with
//   11 terms (the first dropped term, 21!!/288^11, is 1.2e-17).
//
// Accuracy (Testing/Core/TestExactIntegral.cxx, ExactIntegral.*, against Gauss-Legendre
// quadrature in long double of the defining integrals, converged to ~1e-18, over a, b in
// {0, 1e-9, 1e-6, 1e-3, 0.03, 0.1, 0.5, 1, 2, 5, 10, 50, 100, 1e3, 1e4}^2, b = a (1 +- eps)
// for eps in 1e-16 .. 1e-2, 600 random pieces with m in [1e-4, 3e3], and both sides of every
// switch point). Largest relative errors measured:
//                  T        alpha    Psi      W1       W0 and C
//   thin           1.6e-16  3.2e-16  1.8e-16  3.9e-16  5.9e-16
//   moderate       1.9e-16  2.6e-16  2.4e-16  3.4e-16  4.7e-16
//   closed forms   1.7e-16  2.0e-16  7.8e-16  3.3e-15  3.3e-15  (worst at m = 1/2, b ~ a)
//   erfcx, D       2.2e-16, 2.0e-16 on [0, 1e150]
// (T is compared absolutely to 2^-1022 once it underflows.) The tests assert 4e-16 (T,
// alpha), 1.5e-15 (Psi) and 6e-15 (weights and colour). Moving the closed forms' switch down
// to m = 1/32 was measured at 5.5e-13 for W1, as the ~2/m^2 estimate says. Splitting a piece
// into up to 64 parts and compositing them reproduces its colour to 7e-15 and T to
// ~1e-14 (1 + m) (the parts' depths are rounded: T's condition number is m).
//
// Precision: the evaluation is double throughout (the closed forms give up ~10x to
// cancellation near m = 1/2, T spans e^-745, and scalar float arithmetic is no faster). Float
// is enough for what is stored and composited afterwards (hvr::Partial: 6e-8 relative), and
// for the inputs a, b themselves: their rounding perturbs the piece, not the method.
//
// Cost (ExactIntegral.MicroBenchmark prints it; measured, not asserted; throughput, minimum of
// 21 trials, g++ 12 -O3, 2.1 GHz AMD EPYC shared with other jobs): ComputePieceWeights
// thin 8 ns (IntegratePiece 10), moderate 17 (19), closed forms 28 (30), nearly constant 24
// (26), opaque 19 (22). The thin case is ~35 multiply-adds and no library call; the closed
// forms one exp, one sqrt, one division and two table polynomials (one once T underflows).
#ifndef HvrExactIntegral_h
#define HvrExactIntegral_h

namespace hvr
{

/// The weights of one piece: alpha = Opacity, C = Opacity c0 + Back (c1 - c0), Psi =
/// Transmittance + Back, and the front colour's weight W0 = Opacity - Back.
struct PieceWeights
{
  double Transmittance = 1; ///< T = exp(-(a + b) / 2)
  double Opacity = 0;       ///< alpha = 1 - T
  double Back = 0;          ///< W1 = Psi - T, the weight of the back colour c1
};

/// One piece integrated: premultiplied colour C and opacity alpha (and T = 1 - alpha).
struct PieceIntegral
{
  double Transmittance = 1;
  double Opacity = 0;
  double Color[3] = { 0, 0, 0 };
};

/// T, alpha and W1 of the piece of optical depths a, b (finite, >= 0; negative values and NaN
/// count as 0).
PieceWeights ComputePieceWeights(double a, double b);

/// Psi(a, b) = int_0^1 exp(-a s - (b - a) s^2 / 2) ds, the average transmittance.
double AverageTransmittance(double a, double b);

/// T, alpha and C = alpha c0 + W1 (c1 - c0) per channel.
PieceIntegral IntegratePiece(double a, double b, const double c0[3], const double c1[3]);

/// erfcx(x) = exp(x^2) erfc(x): relative error <= 2.2e-16 for x >= 0 (tested); for x < 0 by
/// 2 exp(x^2) - erfcx(-x) (the rounding of x^2 costs ~x^2 ulps; overflows below -26.6).
double Erfcx(double x);

/// Dawson's integral D(x) = exp(-x^2) int_0^x exp(t^2) dt (odd), relative error <= 2.2e-16
/// (tested).
double Dawson(double x);

} // namespace hvr

#endif
