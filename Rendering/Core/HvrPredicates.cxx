#include "HvrPredicates.h"

#include <cmath>

// The filter bounds below assume IEEE double arithmetic without extended precision or
// contraction of a*b+c into fused multiply-adds; the build compiles this file with
// -ffp-contract=off (see Rendering/Core/CMakeLists.txt).

namespace hvr
{
namespace
{
thread_local long long ExactCount = 0;

constexpr double Epsilon = 1.1102230246251565e-16; // 2^-53
// Shewchuk's first-stage error bounds (Adaptive Precision Floating-Point Arithmetic and
// Fast Robust Geometric Predicates, 1997).
constexpr double O3dErrBoundA = (7.0 + 56.0 * Epsilon) * Epsilon;
constexpr double CcwErrBoundA = (3.0 + 16.0 * Epsilon) * Epsilon;

// ---- expansion arithmetic: a value is a sum of non-overlapping doubles, smallest first.
struct Expansion
{
  static constexpr int Capacity = 256;
  double v[Capacity];
  int n = 0;
};

inline void TwoSum(double a, double b, double& x, double& y)
{
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  const double br = b - bv;
  const double ar = a - av;
  y = ar + br;
}

inline void FastTwoSum(double a, double b, double& x, double& y)
{
  x = a + b;
  const double bv = x - a;
  y = b - bv;
}

inline void TwoProduct(double a, double b, double& x, double& y)
{
  x = a * b;
  y = std::fma(a, b, -x);
}

// e <- e + b (Shewchuk's Grow-Expansion with zero elimination).
void Grow(Expansion& e, double b)
{
  double q = b;
  int m = 0;
  for (int i = 0; i < e.n; ++i)
  {
    double h;
    TwoSum(q, e.v[i], q, h);
    if (h != 0.0)
    {
      e.v[m++] = h;
    }
  }
  if (q != 0.0 || m == 0)
  {
    e.v[m++] = q;
  }
  e.n = m;
}

void Add(Expansion& e, const Expansion& f)
{
  for (int i = 0; i < f.n; ++i)
  {
    Grow(e, f.v[i]);
  }
}

// h <- e * b (Scale-Expansion with zero elimination).
void Scale(const Expansion& e, double b, Expansion& h)
{
  h.n = 0;
  if (e.n == 0)
  {
    return;
  }
  double q, hh;
  TwoProduct(e.v[0], b, q, hh);
  if (hh != 0.0)
  {
    h.v[h.n++] = hh;
  }
  for (int i = 1; i < e.n; ++i)
  {
    double t1, t0;
    TwoProduct(e.v[i], b, t1, t0);
    double sum;
    TwoSum(q, t0, sum, hh);
    if (hh != 0.0)
    {
      h.v[h.n++] = hh;
    }
    FastTwoSum(t1, sum, q, hh);
    if (hh != 0.0)
    {
      h.v[h.n++] = hh;
    }
  }
  if (q != 0.0 || h.n == 0)
  {
    h.v[h.n++] = q;
  }
}

// r <- e * f
void Multiply(const Expansion& e, const Expansion& f, Expansion& r)
{
  r.n = 0;
  Expansion t;
  for (int i = 0; i < f.n; ++i)
  {
    Scale(e, f.v[i], t);
    Add(r, t);
  }
}

void Difference(double a, double b, Expansion& e)
{
  double x, y;
  TwoSum(a, -b, x, y);
  e.n = 0;
  if (y != 0.0)
  {
    e.v[e.n++] = y;
  }
  e.v[e.n++] = x;
}

void Negate(Expansion& e)
{
  for (int i = 0; i < e.n; ++i)
  {
    e.v[i] = -e.v[i];
  }
}

int Sign(const Expansion& e)
{
  for (int i = e.n - 1; i >= 0; --i)
  {
    if (e.v[i] > 0.0)
    {
      return 1;
    }
    if (e.v[i] < 0.0)
    {
      return -1;
    }
  }
  return 0;
}

// Exact (p*q - r*s) for expansions.
void CrossTerm(const Expansion& p,
  const Expansion& q,
  const Expansion& r,
  const Expansion& s,
  Expansion& out)
{
  Multiply(p, q, out);
  Expansion rs;
  Multiply(r, s, rs);
  Negate(rs);
  Add(out, rs);
}

int Orient3DExact(const double a[3], const double b[3], const double c[3], const double d[3])
{
  ++ExactCount;
  // det = (b-a) . ((c-a) x (d-a)) which equals ((b-a) x (c-a)) . (d-a).
  Expansion u[3], v[3], w[3];
  for (int i = 0; i < 3; ++i)
  {
    Difference(b[i], a[i], u[i]);
    Difference(c[i], a[i], v[i]);
    Difference(d[i], a[i], w[i]);
  }
  Expansion cx, cy, cz; // v x w
  CrossTerm(v[1], w[2], v[2], w[1], cx);
  CrossTerm(v[2], w[0], v[0], w[2], cy);
  CrossTerm(v[0], w[1], v[1], w[0], cz);
  Expansion det, t;
  Multiply(u[0], cx, det);
  Multiply(u[1], cy, t);
  Add(det, t);
  Multiply(u[2], cz, t);
  Add(det, t);
  return Sign(det);
}

int Orient2DExact(double ax, double ay, double bx, double by, double cx, double cy)
{
  ++ExactCount;
  Expansion ux, uy, vx, vy, r;
  Difference(bx, ax, ux);
  Difference(by, ay, uy);
  Difference(cx, ax, vx);
  Difference(cy, ay, vy);
  CrossTerm(ux, vy, uy, vx, r);
  return Sign(r);
}

int Orient2D(double ax, double ay, double bx, double by, double cx, double cy)
{
  const double l = (bx - ax) * (cy - ay);
  const double r = (by - ay) * (cx - ax);
  const double det = l - r;
  const double bound = CcwErrBoundA * (std::fabs(l) + std::fabs(r));
  if (det > bound)
  {
    return 1;
  }
  if (-det > bound)
  {
    return -1;
  }
  if (l == 0.0 && r == 0.0)
  {
    // both products exactly zero only if a factor is exactly zero (differences of doubles
    // are zero only for equal operands), so the determinant is exactly zero.
    return 0;
  }
  return Orient2DExact(ax, ay, bx, by, cx, cy);
}
} // namespace

int Orient3D(const double a[3], const double b[3], const double c[3], const double d[3])
{
  // Evaluate det[a-d, b-d, c-d] as in Shewchuk's orient3d; our sign is its opposite.
  const double adx = a[0] - d[0], bdx = b[0] - d[0], cdx = c[0] - d[0];
  const double ady = a[1] - d[1], bdy = b[1] - d[1], cdy = c[1] - d[1];
  const double adz = a[2] - d[2], bdz = b[2] - d[2], cdz = c[2] - d[2];

  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;

  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
    (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
    (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  const double bound = O3dErrBoundA * permanent;
  if (det > bound)
  {
    return -1;
  }
  if (-det > bound)
  {
    return 1;
  }
  return Orient3DExact(a, b, c, d);
}

int NormalComponentSign(const double a[3], const double b[3], const double c[3], int axis)
{
  const int i = (axis + 1) % 3;
  const int j = (axis + 2) % 3;
  return Orient2D(a[i], a[j], b[i], b[j], c[i], c[j]);
}

int Orient3DPerturbed(const double a[3], const double b[3], const double c[3], const double d[3])
{
  const int s = Orient3D(a, b, c, d);
  if (s != 0)
  {
    return s;
  }
  // d + eps*e_x + eps^2*e_y + eps^3*e_z: the first-order terms are the normal's components.
  for (int axis = 0; axis < 3; ++axis)
  {
    const int n = NormalComponentSign(a, b, c, axis);
    if (n != 0)
    {
      return n;
    }
  }
  return 0;
}

long long ExactPredicateCount()
{
  return ExactCount;
}

} // namespace hvr
