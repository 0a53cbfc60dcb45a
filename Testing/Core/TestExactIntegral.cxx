// Tests of HvrExactIntegral.h against an independent reference: Gauss-Legendre quadrature in
// long double (64-bit mantissa) of the defining integrals, on panels placed where the exponent
// grows by 1, so that every panel's integrand is a smooth, well-scaled function.
#include "HvrExactIntegral.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace
{
using LD = long double;

// ---- the reference -------------------------------------------------------------------------

/// Gauss-Legendre nodes and weights on [-1, 1], by Newton's method on P_n in long double.
struct GaussLegendre
{
  static constexpr int N = 20;
  LD X[N], W[N];
  GaussLegendre()
  {
    const LD pi = 3.14159265358979323846264338327950288L;
    for (int i = 0; i < N; ++i)
    {
      LD x = std::cos(pi * (i + 0.75L) / (N + 0.5L));
      for (int it = 0; it < 100; ++it)
      {
        LD p0 = 1, p1 = x;
        for (int k = 2; k <= N; ++k)
        {
          const LD p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        const LD dp = N * (x * p1 - p0) / (x * x - 1);
        const LD dx = p1 / dp;
        x -= dx;
        if (std::fabs(dx) < 1e-21L)
        {
          break;
        }
      }
      LD p0 = 1, p1 = x;
      for (int k = 2; k <= N; ++k)
      {
        const LD p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      const LD dp = N * (x * p1 - p0) / (x * x - 1);
      this->X[i] = x;
      this->W[i] = 2 / ((1 - x * x) * dp * dp);
    }
  }
};

const GaussLegendre& GL()
{
  static const GaussLegendre g;
  return g;
}

/// sum over the panels [breaks[i], breaks[i+1]] (each cut into `split` equal parts) of the
/// 20-point Gauss-Legendre rule, for K integrands at once.
template<int K>
void Quadrature(const std::function<void(LD, LD*)>& f,
  const std::vector<LD>& breaks,
  int split,
  LD out[K])
{
  const GaussLegendre& g = GL();
  for (int k = 0; k < K; ++k)
  {
    out[k] = 0;
  }
  LD v[K];
  for (size_t i = 0; i + 1 < breaks.size(); ++i)
  {
    for (int j = 0; j < split; ++j)
    {
      const LD lo = breaks[i] + (breaks[i + 1] - breaks[i]) * j / split;
      const LD hi = breaks[i] + (breaks[i + 1] - breaks[i]) * (j + 1) / split;
      const LD c = (lo + hi) / 2, h = (hi - lo) / 2;
      for (int n = 0; n < GaussLegendre::N; ++n)
      {
        f(c + h * g.X[n], v);
        for (int k = 0; k < K; ++k)
        {
          out[k] += h * g.W[n] * v[k];
        }
      }
    }
  }
}

/// The piece with optical depths a, b and colours c0, c1, integrated directly:
///   Psi = int_0^1 exp(-q(s)) ds,  q(s) = a s + (b - a) s^2 / 2,
///   C   = int_0^1 (c0 + (c1 - c0) s) (a + (b - a) s) exp(-q(s)) ds   (per channel),
/// and the weights W0 (c0 = 1, c1 = 0) and W1 (c0 = 0, c1 = 1), on panels that end where q
/// reaches 1, 2, ... (up to 250: beyond, everything is below e^-249 of what came before).
struct Reference
{
  LD T, Alpha, Psi, Front, Back;
  LD Color[3];
};

Reference ReferencePiece(double a, double b, const double c0[3], const double c1[3], int split = 2)
{
  const LD A = a, D = static_cast<LD>(b) - static_cast<LD>(a);
  const LD m = (static_cast<LD>(a) + static_cast<LD>(b)) / 2;
  auto qinv = [&](LD p) { return 2 * p / (A + std::sqrt(A * A + 2 * D * p)); };
  const LD pmax = std::min<LD>(m, 250);
  const LD send = pmax < m ? qinv(pmax) : 1;
  std::vector<LD> breaks;
  for (int j = 0; j <= 8; ++j)
  {
    breaks.push_back(send * j / 8);
  }
  for (int k = 1; k < pmax; ++k)
  {
    breaks.push_back(qinv(k));
  }
  std::sort(breaks.begin(), breaks.end());
  LD v[6];
  Quadrature<6>(
    [&](LD s, LD* out)
    {
      const LD e = std::exp(-(A * s + D * s * s / 2));
      const LD tau = A + D * s;
      out[0] = e;
      out[1] = (1 - s) * tau * e;
      out[2] = s * tau * e;
      for (int i = 0; i < 3; ++i)
      {
        out[3 + i] = (c0[i] + (static_cast<LD>(c1[i]) - c0[i]) * s) * tau * e;
      }
    },
    breaks,
    split,
    v);
  Reference r;
  r.T = std::exp(-m);
  r.Alpha = -std::expm1(-m);
  r.Psi = v[0];
  r.Front = v[1];
  r.Back = v[2];
  for (int i = 0; i < 3; ++i)
  {
    r.Color[i] = v[3 + i];
  }
  return r;
}

/// erfcx(x) = 2/sqrt(pi) int_0^inf exp(-t (t + 2 x)) dt, panels where the exponent reaches
/// 1, 2, ..., 100.
LD ReferenceErfcx(LD x)
{
  auto pinv = [&](LD p) { return p / (x + std::sqrt(x * x + p)); }; // t (t + 2x) = p
  std::vector<LD> breaks{ 0 };
  for (int k = 1; k <= 100; ++k)
  {
    breaks.push_back(pinv(k));
  }
  LD v[1];
  Quadrature<1>([&](LD t, LD* out) { out[0] = std::exp(-t * (t + 2 * x)); }, breaks, 2, v);
  return v[0] * 2 / std::sqrt(3.14159265358979323846264338327950288L);
}

/// D(x) = int_0^x exp(-u (2 x - u)) du, panels where the exponent reaches 1, 2, ..., 100.
LD ReferenceDawson(LD x)
{
  const LD pmax = std::min<LD>(x * x, 100);
  auto pinv = [&](LD p) { return p / (x + std::sqrt(x * x - p)); }; // u (2x - u) = p
  const LD uend = pmax < x * x ? pinv(pmax) : x;
  std::vector<LD> breaks;
  for (int j = 0; j <= 4; ++j)
  {
    breaks.push_back(uend * j / 4);
  }
  for (int k = 1; k < pmax; ++k)
  {
    breaks.push_back(pinv(k));
  }
  std::sort(breaks.begin(), breaks.end());
  LD v[1];
  Quadrature<1>([&](LD u, LD* out) { out[0] = std::exp(-u * (2 * x - u)); }, breaks, 2, v);
  return v[0];
}

// ---- error bookkeeping ---------------------------------------------------------------------

/// Relative error, with the denominator kept at or above the smallest normal double (T
/// underflows for large m: there the result is compared absolutely, to 2^-1022).
double RelErr(double x, LD ref)
{
  return static_cast<double>(std::fabs(x - ref) / std::max<LD>(std::fabs(ref), DBL_MIN));
}

const char* RegimeName(double a, double b)
{
  const double m = 0.5 * (a + b);
  return m < 1.0 / 32 ? "thin" : m < 0.5 ? "moderate" : a == b ? "constant" : "closed form";
}

struct Worst
{
  double Err = 0;
  double A = 0, B = 0;
};

struct ErrorTable
{
  // [regime][quantity]
  static constexpr int R = 4, Q = 6;
  const char* Regimes[R] = { "thin", "moderate", "closed form", "constant" };
  const char* Quantities[Q] = { "T", "alpha", "Psi", "W1", "W0", "C" };
  Worst W[R][Q];
  void Add(double a, double b, int q, double err)
  {
    const std::string name = RegimeName(a, b);
    for (int r = 0; r < R; ++r)
    {
      if (name == this->Regimes[r] && err > this->W[r][q].Err)
      {
        this->W[r][q] = { err, a, b };
      }
    }
  }
  void Print(const char* title) const
  {
    std::printf("%s: max relative error (pair a, b)\n", title);
    for (int r = 0; r < R; ++r)
    {
      std::printf("  %-12s", this->Regimes[r]);
      for (int q = 0; q < Q; ++q)
      {
        std::printf(" %s %.1e", this->Quantities[q], this->W[r][q].Err);
      }
      std::printf("\n");
    }
    for (int q = 0; q < Q; ++q)
    {
      double e = 0, a = 0, b = 0;
      for (int r = 0; r < R; ++r)
      {
        if (this->W[r][q].Err > e)
        {
          e = this->W[r][q].Err;
          a = this->W[r][q].A;
          b = this->W[r][q].B;
        }
      }
      std::printf("  worst %-5s %.2e at a = %.17g, b = %.17g\n", this->Quantities[q], e, a, b);
    }
  }
};

// Bounds asserted (the achieved values are printed by the tests; see HvrExactIntegral.h).
constexpr double kTolT = 4e-16;     // T, alpha: one exp or expm1 and one correction
constexpr double kTolPsi = 1.5e-15; // Psi
constexpr double kTolW = 6e-15;     // W1, W0 and the colour (cancellation near m = 1/2)

const double kColor0[3] = { 1, 0, 0.25 }; // channel 0: W0 alone; 1: W1 alone; 2: both
const double kColor1[3] = { 0, 1, 0.75 };

void CheckPiece(double a, double b, ErrorTable& table)
{
  const Reference ref = ReferencePiece(a, b, kColor0, kColor1);
  const hvr::PieceWeights w = hvr::ComputePieceWeights(a, b);
  const hvr::PieceIntegral p = hvr::IntegratePiece(a, b, kColor0, kColor1);
  const double psi = hvr::AverageTransmittance(a, b);
  const double errs[6] = { RelErr(w.Transmittance, ref.T),
    RelErr(w.Opacity, ref.Alpha),
    RelErr(psi, ref.Psi),
    RelErr(w.Back, ref.Back),
    RelErr(w.Opacity - w.Back, ref.Front),
    std::max({ RelErr(p.Color[0], ref.Color[0]),
      RelErr(p.Color[1], ref.Color[1]),
      RelErr(p.Color[2], ref.Color[2]) }) };
  for (int q = 0; q < 6; ++q)
  {
    table.Add(a, b, q, errs[q]);
  }
  SCOPED_TRACE(
    testing::Message() << "a = " << a << ", b = " << b << " (" << RegimeName(a, b) << ")");
  EXPECT_LE(errs[0], kTolT);
  EXPECT_LE(errs[1], kTolT);
  EXPECT_LE(errs[2], kTolPsi);
  EXPECT_LE(errs[3], kTolW);
  EXPECT_LE(errs[4], kTolW);
  EXPECT_LE(errs[5], kTolW);
  EXPECT_EQ(p.Transmittance, w.Transmittance);
  EXPECT_EQ(p.Opacity, w.Opacity);
  // W1 <= 2 W0 (HvrExactIntegral.h): the colour's one subtraction loses at most a factor 3.
  EXPECT_LE(ref.Back, 2 * ref.Front * (1 + 1e-15L));
}

const std::vector<double>
  kGrid = { 0, 1e-9, 1e-6, 1e-3, 0.03, 0.1, 0.5, 1, 2, 5, 10, 50, 100, 1e3, 1e4 };

} // namespace

TEST(ExactIntegral, ReferenceQuadratureIsConverged)
{
  // 2.5 times as many panels agree to the rounding of the long double sums (~1e-18), 100
  // times below the double results checked against it.
  const double pairs[][2] = {
    { 0, 1e4 }, { 1e4, 0 }, { 1e4, 1e4 }, { 0.5, 0.5 }, { 1e-9, 2 }, { 50, 1e-6 }, { 3, 7 }
  };
  for (const auto& ab : pairs)
  {
    const Reference r1 = ReferencePiece(ab[0], ab[1], kColor0, kColor1, 2);
    const Reference r2 = ReferencePiece(ab[0], ab[1], kColor0, kColor1, 5);
    EXPECT_LE(std::fabs(r1.Psi / r2.Psi - 1), 1e-17L) << ab[0] << " " << ab[1];
    EXPECT_LE(std::fabs(r1.Back / r2.Back - 1), 1e-17L) << ab[0] << " " << ab[1];
    EXPECT_LE(std::fabs(r1.Front / r2.Front - 1), 1e-17L) << ab[0] << " " << ab[1];
    // W0 + W1 = 1 - T: the quadrature reproduces the exact opacity.
    EXPECT_LE(std::fabs((r1.Front + r1.Back) / r1.Alpha - 1), 1e-17L) << ab[0] << " " << ab[1];
    // Psi = T + W1 (integration by parts).
    EXPECT_LE(std::fabs((r1.T + r1.Back) / r1.Psi - 1), 1e-17L) << ab[0] << " " << ab[1];
  }
}

TEST(ExactIntegral, ErfcxAndDawsonMatchTheirIntegrals)
{
  std::mt19937 rng(7);
  std::vector<double> xs = { 0,
    1e-300,
    1e-12,
    1e-6,
    0.2499999999999999,
    0.25,
    0.5,
    1,
    0.9241,
    11.999999999999998,
    12,
    12.000000000000002,
    20,
    100,
    1e4,
    1e8,
    1e150 };
  std::uniform_real_distribution<double> u(0, 13);
  for (int i = 0; i < 400; ++i)
  {
    xs.push_back(u(rng));
  }
  double worstE = 0, worstD = 0;
  for (double x : xs)
  {
    const double e = RelErr(hvr::Erfcx(x), ReferenceErfcx(x));
    const LD dref = ReferenceDawson(x);
    const double d = x == 0 ? std::fabs(hvr::Dawson(x)) : RelErr(hvr::Dawson(x), dref);
    worstE = std::max(worstE, e);
    worstD = std::max(worstD, d);
    EXPECT_LE(e, 4e-16) << "erfcx(" << x << ")";
    EXPECT_LE(d, 4e-16) << "dawson(" << x << ")";
  }
  std::printf("erfcx: max relative error %.2e; Dawson: %.2e (%zu points in [0, 1e150])\n",
    worstE,
    worstD,
    xs.size());
  // Negative arguments (not used by the piece integral): D is odd, erfcx(-x) = 2 e^(x^2) -
  // erfcx(x).
  for (double x : { 0.1, 0.7, 3.0, 20.0 })
  {
    EXPECT_EQ(hvr::Dawson(-x), -hvr::Dawson(x));
    const LD ref = std::exp(static_cast<LD>(x) * x) * std::erfc(-static_cast<LD>(x));
    EXPECT_LE(RelErr(hvr::Erfcx(-x), ref), 1e-15) << x;
  }
}

TEST(ExactIntegral, GridOfOpticalDepths)
{
  ErrorTable table;
  for (double a : kGrid)
  {
    for (double b : kGrid)
    {
      CheckPiece(a, b, table);
    }
  }
  table.Print("grid a, b in {0, 1e-9, ..., 1e4}^2");
}

TEST(ExactIntegral, NearlyConstantAttenuation)
{
  // The closed forms divide by sqrt(|b - a|): b = a (1 +- eps) is their removable singularity.
  ErrorTable table;
  for (double a : kGrid)
  {
    for (double eps : { 1e-16, 1e-14, 1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2 })
    {
      CheckPiece(a, a * (1 + eps), table);
      CheckPiece(a, a * (1 - eps), table);
      CheckPiece(a * (1 + eps), a, table);
    }
  }
  table.Print("b = a (1 +- eps), eps in [1e-16, 1e-2]");
}

TEST(ExactIntegral, RandomPiecesAndSwitchPoints)
{
  ErrorTable table;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 600; ++i)
  {
    // m log-uniform in [1e-4, 3e3], (b - a) / (a + b) uniform in [-1, 1]
    const double m = std::pow(10.0, -4 + 7.5 * u(rng));
    const double t = 2 * u(rng) - 1;
    CheckPiece(m * (1 - t), m * (1 + t), table);
  }
  // Both sides of every switch between regimes (m = 1/32, m = 1/2), and of the switch of
  // erfcx and D between their tables and asymptotic series (argument 12).
  for (double mm : { 1.0 / 32, 0.5 })
  {
    for (double f : { 1 - 1e-15, 1.0, 1 + 1e-15 })
    {
      for (double t : { -1.0, -0.999, -0.5, -1e-6, 0.0, 1e-6, 0.5, 0.999, 1.0 })
      {
        CheckPiece(mm * f * (1 - t), mm * f * (1 + t), table);
      }
    }
  }
  for (double x : { 11.999, 12.0, 12.001 })
  {
    for (double d : { 0.01, 0.5, 3.0 })
    {
      // a / sqrt(2 |d|) = x with b = a +- d
      const double a = x * std::sqrt(2 * d);
      CheckPiece(a, a + d, table);
      CheckPiece(a + d, a, table);
    }
  }
  table.Print("600 random pieces, m in [1e-4, 3e3], and the switch points");
}

TEST(ExactIntegral, ZeroOpacity)
{
  const hvr::PieceWeights w = hvr::ComputePieceWeights(0, 0);
  EXPECT_EQ(w.Transmittance, 1.0);
  EXPECT_EQ(w.Opacity, 0.0);
  EXPECT_EQ(w.Back, 0.0);
  EXPECT_EQ(hvr::AverageTransmittance(0, 0), 1.0);
  const hvr::PieceIntegral p = hvr::IntegratePiece(0, 0, kColor0, kColor1);
  for (double c : p.Color)
  {
    EXPECT_EQ(c, 0.0);
  }
  EXPECT_EQ(p.Opacity, 0.0);
  // The smallest optical depths: opacity and colour still positive and relatively accurate.
  const double tiny[] = { 4.9406564584124654e-324, 1e-310, 1e-300, 1e-100 };
  for (double a : tiny)
  {
    const hvr::PieceWeights wt = hvr::ComputePieceWeights(a, a);
    EXPECT_EQ(wt.Opacity, a) << a;
    EXPECT_EQ(wt.Transmittance, 1.0) << a;
    EXPECT_GE(wt.Back, 0.0) << a;
    EXPECT_LE(wt.Back, wt.Opacity) << a;
  }
}

TEST(ExactIntegral, NegativeDepthsCountAsZero)
{
  // A transfer function's rounding may hand in -0 or -1e-17: no table is read out of range.
  for (double b : { 0.0, 1e-3, 0.3, 7.0, 1e4 })
  {
    for (double neg : { -0.0, -1e-17, -1.0 })
    {
      const hvr::PieceWeights w = hvr::ComputePieceWeights(neg, b);
      const hvr::PieceWeights z = hvr::ComputePieceWeights(0, b);
      EXPECT_EQ(w.Transmittance, z.Transmittance);
      EXPECT_EQ(w.Opacity, z.Opacity);
      EXPECT_EQ(w.Back, z.Back);
      const hvr::PieceWeights w2 = hvr::ComputePieceWeights(b, neg);
      const hvr::PieceWeights z2 = hvr::ComputePieceWeights(b, 0);
      EXPECT_EQ(w2.Back, z2.Back);
    }
  }
}

TEST(ExactIntegral, ConstantColorIsColorTimesOpacity)
{
  const double c[3] = { 0.3, 0.7, 1.0 };
  std::vector<double> depths = kGrid;
  depths.push_back(1e300);
  for (double a : depths)
  {
    for (double b : depths)
    {
      const hvr::PieceIntegral p = hvr::IntegratePiece(a, b, c, c);
      for (int i = 0; i < 3; ++i)
      {
        // C = c (1 - T) exactly: the back weight multiplies c1 - c0 = 0.
        EXPECT_EQ(p.Color[i], c[i] * p.Opacity) << a << " " << b;
      }
    }
  }
}

TEST(ExactIntegral, OpaquePiecesAreFiniteAndNearOne)
{
  const double big[] = {
    20, 37, 40, 100, 700, 744, 745, 746, 800, 1e4, 1e6, 1e100, 1e300, DBL_MAX
  };
  for (double a : big)
  {
    for (double b : { 0.0, 1e-9, 0.5, 1.0, 30.0, 1e4, 1e300, DBL_MAX })
    {
      for (int swap = 0; swap < 2; ++swap)
      {
        const double x = swap ? b : a, y = swap ? a : b;
        const hvr::PieceWeights w = hvr::ComputePieceWeights(x, y);
        const double psi = hvr::AverageTransmittance(x, y);
        SCOPED_TRACE(testing::Message() << "a = " << x << ", b = " << y);
        ASSERT_TRUE(std::isfinite(w.Transmittance) && std::isfinite(w.Opacity) &&
          std::isfinite(w.Back) && std::isfinite(psi));
        EXPECT_GE(w.Transmittance, 0.0);
        EXPECT_LE(w.Opacity, 1.0);
        EXPECT_GE(w.Back, 0.0);
        EXPECT_LE(w.Back, w.Opacity);
        EXPECT_GE(psi, w.Transmittance);
        // alpha = 1 - T to the last bit of 1, and T relatively accurate while it is normal.
        EXPECT_LE(std::fabs(w.Opacity - (1 - w.Transmittance)), DBL_EPSILON);
        const LD m = (static_cast<LD>(x) + static_cast<LD>(y)) / 2;
        EXPECT_LE(RelErr(w.Transmittance, std::exp(-m)), kTolT);
        if (x + y <= 2e4)
        {
          // Psi -> 1 / a for a >> 1 and sqrt(pi / (2 b)) for a = 0: checked against the
          // reference where the quadrature is affordable.
          const Reference ref = ReferencePiece(x, y, kColor0, kColor1);
          EXPECT_LE(RelErr(psi, ref.Psi), kTolPsi);
          EXPECT_LE(RelErr(w.Back, ref.Back), kTolW);
        }
      }
    }
  }
  // The limits themselves.
  EXPECT_NEAR(hvr::AverageTransmittance(1e4, 1e4) * 1e4, 1.0, 1e-15);
  EXPECT_NEAR(hvr::AverageTransmittance(1e8, 0) * 1e8, 1.0, 1e-7);
  EXPECT_NEAR(hvr::AverageTransmittance(0, 1e4) / std::sqrt(3.141592653589793 / 2e4), 1.0, 1e-15);
}

namespace
{
struct Composite
{
  double T = 1;
  double C[3] = { 0, 0, 0 };
};

/// The piece [0, 1] of optical depths a, b and colours c0, c1 cut at the fractions cuts
/// (increasing, in (0, 1)), each part integrated on its own and composited front to back:
/// C = C1 + T1 C2, T = T1 T2.
Composite SplitAndComposite(double a,
  double b,
  const double c0[3],
  const double c1[3],
  const std::vector<double>& cuts)
{
  std::vector<double> f = { 0 };
  f.insert(f.end(), cuts.begin(), cuts.end());
  f.push_back(1);
  Composite r;
  for (size_t i = 0; i + 1 < f.size(); ++i)
  {
    const double len = f[i + 1] - f[i];
    const double tf = a + (b - a) * f[i], tb = a + (b - a) * f[i + 1]; // tau L at the ends
    double cf[3], cb[3];
    for (int k = 0; k < 3; ++k)
    {
      cf[k] = c0[k] + (c1[k] - c0[k]) * f[i];
      cb[k] = c0[k] + (c1[k] - c0[k]) * f[i + 1];
    }
    const hvr::PieceIntegral p = hvr::IntegratePiece(tf * len, tb * len, cf, cb);
    for (int k = 0; k < 3; ++k)
    {
      r.C[k] += r.T * p.Color[k];
    }
    r.T *= p.Transmittance;
  }
  return r;
}
} // namespace

TEST(ExactIntegral, SplitPiecesCompositeToTheWhole)
{
  // What makes a segment cut by a rank or tile boundary integrate to the same value. The parts'
  // optical depths are rounded, so the whole is reproduced to the conditioning of T (m eps)
  // and to a few ulps of the colour, across the regimes (a part of a closed-form piece may be
  // thin or moderate).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  double worstC = 0, worstT = 0;
  std::vector<double> depths = kGrid;
  for (double a : depths)
  {
    for (double b : depths)
    {
      const hvr::PieceIntegral whole = hvr::IntegratePiece(a, b, kColor0, kColor1);
      std::vector<std::vector<double>> cutSets = {
        { 0.5 }, { 1e-3 }, { 0.999 }, { u(rng) }, { 0.25, 0.5, 0.75 }
      };
      std::vector<double> many;
      for (int k = 1; k < 64; ++k)
      {
        many.push_back(k / 64.0);
      }
      cutSets.push_back(many);
      for (const auto& cuts : cutSets)
      {
        const Composite c = SplitAndComposite(a, b, kColor0, kColor1, cuts);
        const double m = 0.5 * (a + b);
        const double tolT = (4.0 * (cuts.size() + 1) + 4 * m) * DBL_EPSILON;
        const double errT = RelErr(c.T, whole.Transmittance);
        worstT = std::max(worstT, errT / (1 + m));
        EXPECT_LE(errT, tolT) << a << " " << b << " cuts " << cuts.size();
        for (int k = 0; k < 3; ++k)
        {
          const double errC = RelErr(c.C[k], whole.Color[k]);
          worstC = std::max(worstC, errC);
          EXPECT_LE(errC, 2e-14) << a << " " << b << " channel " << k << " cuts " << cuts.size();
        }
      }
    }
  }
  std::printf("split and composite: max relative colour difference %.2e, T difference "
              "%.2e (1 + m)\n",
    worstC,
    worstT);
}

TEST(ExactIntegral, MicroBenchmark)
{
  // Measured, not asserted: ns per call of ComputePieceWeights and of IntegratePiece, as
  // throughput over 4096 pieces of each kind; the minimum and the median of 21 trials (the
  // machine may be shared: the minimum is the undisturbed cost).
  struct Kind
  {
    const char* Name;
    double MLo, MHi, TLo, THi;
  };
  const Kind kinds[] = { { "thin          m in [1e-4, 1/32)", 1e-4, 1.0 / 32, -1, 1 },
    { "moderate      m in [1/32, 1/2) ", 1.0 / 32, 0.5, -1, 1 },
    { "closed form   m in [1/2, 20)   ", 0.5, 20, -1, 1 },
    { "nearly const. m in [1/2, 20)   ", 0.5, 20, -1e-6, 1e-6 },
    { "opaque        m in [100, 1e4)  ", 100, 1e4, -1, 1 } };
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  constexpr int n = 4096, reps = 4, trials = 21;
  double sink = 0;
  for (const Kind& k : kinds)
  {
    std::vector<double> a(n), b(n);
    for (int i = 0; i < n; ++i)
    {
      const double m = k.MLo * std::pow(k.MHi / k.MLo, u(rng));
      const double t = k.TLo + (k.THi - k.TLo) * u(rng);
      a[i] = m * (1 - t);
      b[i] = m * (1 + t);
    }
    std::vector<double> tw, tp;
    for (int trial = 0; trial < trials; ++trial)
    {
      auto t0 = std::chrono::steady_clock::now();
      for (int r = 0; r < reps; ++r)
      {
        for (int i = 0; i < n; ++i)
        {
          const hvr::PieceWeights w = hvr::ComputePieceWeights(a[i], b[i]);
          sink += w.Back + w.Opacity;
        }
      }
      auto t1 = std::chrono::steady_clock::now();
      for (int r = 0; r < reps; ++r)
      {
        for (int i = 0; i < n; ++i)
        {
          const hvr::PieceIntegral p = hvr::IntegratePiece(a[i], b[i], kColor0, kColor1);
          sink += p.Color[0] + p.Color[1] + p.Color[2];
        }
      }
      auto t2 = std::chrono::steady_clock::now();
      const double per = 1e9 / (double(n) * reps);
      tw.push_back(std::chrono::duration<double>(t1 - t0).count() * per);
      tp.push_back(std::chrono::duration<double>(t2 - t1).count() * per);
    }
    std::sort(tw.begin(), tw.end());
    std::sort(tp.begin(), tp.end());
    std::printf("%s: ComputePieceWeights %5.1f ns (median %5.1f), IntegratePiece %5.1f ns "
                "(median %5.1f)\n",
      k.Name,
      tw[0],
      tw[trials / 2],
      tp[0],
      tp[trials / 2]);
  }
  EXPECT_TRUE(std::isfinite(sink));
}
