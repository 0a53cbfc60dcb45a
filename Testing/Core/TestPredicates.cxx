#include "HvrPredicates.h"

#include <gtest/gtest.h>

#include <random>

namespace
{
// Exact reference on integer coordinates (|c| < 2^20): products fit in __int128.
int ReferenceOrient(const long long a[3],
  const long long b[3],
  const long long c[3],
  const long long d[3])
{
  __int128 u[3], v[3], w[3];
  for (int i = 0; i < 3; ++i)
  {
    u[i] = b[i] - a[i];
    v[i] = c[i] - a[i];
    w[i] = d[i] - a[i];
  }
  const __int128 n0 = u[1] * v[2] - u[2] * v[1];
  const __int128 n1 = u[2] * v[0] - u[0] * v[2];
  const __int128 n2 = u[0] * v[1] - u[1] * v[0];
  const __int128 det = n0 * w[0] + n1 * w[1] + n2 * w[2];
  return det > 0 ? 1 : (det < 0 ? -1 : 0);
}
} // namespace

TEST(Predicates, MatchesExactIntegerArithmetic)
{
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<long long> coord(-(1 << 19), 1 << 19);
  int zeros = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    long long p[4][3];
    for (auto& q : p)
    {
      for (auto& c : q)
      {
        c = coord(rng);
      }
    }
    if (trial % 2 == 0)
    {
      // Force coplanarity: d = a + s (b - a) + t (c - a) with small integers s, t.
      const long long s = coord(rng) % 3, t = coord(rng) % 3;
      for (int i = 0; i < 3; ++i)
      {
        p[3][i] = p[0][i] + s * (p[1][i] - p[0][i]) + t * (p[2][i] - p[0][i]);
      }
    }
    double d[4][3];
    for (int i = 0; i < 4; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        d[i][c] = static_cast<double>(p[i][c]);
      }
    }
    const int ref = ReferenceOrient(p[0], p[1], p[2], p[3]);
    zeros += ref == 0;
    ASSERT_EQ(hvr::Orient3D(d[0], d[1], d[2], d[3]), ref) << "trial " << trial;
  }
  EXPECT_GT(zeros, 5000);
}

TEST(Predicates, NearlyCoplanarDoublesUseTheExactPath)
{
  // Points on the plane x + y + z = 1 given in binary fractions, with d moved off the plane
  // by one unit in the last place: the filter cannot decide, the exact path must.
  const double a[3] = { 1, 0, 0 }, b[3] = { 0, 1, 0 }, c[3] = { 0, 0, 1 };
  const double on[3] = { 0.25, 0.25, 0.5 };
  const double above[3] = { 0.25, 0.25, std::nextafter(0.5, 1.0) };
  const double below[3] = { 0.25, 0.25, std::nextafter(0.5, 0.0) };
  EXPECT_EQ(hvr::Orient3D(a, b, c, on), 0);
  // The normal (b-a)x(c-a) = (1,1,1) points away from the origin.
  EXPECT_EQ(hvr::Orient3D(a, b, c, above), 1);
  EXPECT_EQ(hvr::Orient3D(a, b, c, below), -1);
}

TEST(Predicates, PerturbedIsNeverZeroAndAntisymmetric)
{
  const double a[3] = { 0, 0, 0 }, b[3] = { 1, 0, 0 }, c[3] = { 0, 1, 0 };
  const double ps[][3] = {
    { 0.5, 0.25, 0 }, { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, 0.5, 0 }, { 7, -3, 0 }
  };
  for (const auto& p : ps)
  {
    const int s = hvr::Orient3DPerturbed(a, b, c, p);
    EXPECT_NE(s, 0);
    EXPECT_EQ(hvr::Orient3DPerturbed(a, c, b, p), -s); // the neighbour's view of the face
    EXPECT_EQ(hvr::Orient3DPerturbed(b, c, a, p), s);  // cyclic order does not matter
  }
  // A plane containing the x axis direction: the x perturbation has no effect, y decides.
  const double e[3] = { 0, 0, 0 }, f[3] = { 1, 0, 0 }, g[3] = { 0, 0, 1 };
  const double q[3] = { 3, 0, 5 };
  EXPECT_NE(hvr::Orient3DPerturbed(e, f, g, q), 0);
}

TEST(Predicates, PointOnSharedEdgeIsClaimedByExactlyOneTetOfAFan)
{
  // Eight tets around the edge (0,0,-1)-(0,0,1); query points on the edge, on the fan's
  // internal faces and at its vertices.
  const double bot[3] = { 0, 0, -1 }, top[3] = { 0, 0, 1 };
  double ring[8][3];
  for (int i = 0; i < 8; ++i)
  {
    const double ang = i * 3.14159265358979323846 / 4;
    ring[i][0] = std::round(std::cos(ang) * 4) / 4;
    ring[i][1] = std::round(std::sin(ang) * 4) / 4;
    ring[i][2] = 0;
  }
  auto inside = [](const double* v[4], const double p[3])
  {
    // Orient v so that v3 is on the positive side of (v0, v1, v2).
    const double* w[4] = { v[0], v[1], v[2], v[3] };
    if (hvr::Orient3D(w[0], w[1], w[2], w[3]) < 0)
    {
      std::swap(w[0], w[1]);
    }
    static const int faces[4][3] = { { 0, 1, 2 }, { 0, 3, 1 }, { 0, 2, 3 }, { 1, 3, 2 } };
    for (const auto& f : faces)
    {
      if (hvr::Orient3DPerturbed(w[f[0]], w[f[1]], w[f[2]], p) <= 0)
      {
        return false;
      }
    }
    return true;
  };
  const double queries[][3] = { { 0, 0, 0 },
    { 0, 0, 0.5 },
    { 0, 0, -0.25 },
    { 0.125, 0, 0.25 },
    { 0, 0.125, -0.5 },
    { 0.5, 0, 0 },
    { 0, 0, 0.999 } };
  for (const auto& q : queries)
  {
    int claims = 0;
    for (int i = 0; i < 8; ++i)
    {
      const double* up[4] = { bot, top, ring[i], ring[(i + 1) % 8] };
      claims += inside(up, q);
    }
    EXPECT_EQ(claims, 1) << q[0] << " " << q[1] << " " << q[2];
  }
}
