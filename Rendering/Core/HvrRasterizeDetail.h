// Pieces the reference and the SIMD rasterizer share (HvrRasterize.h): exact sample-index
// searches, the per-pixel emission of segments with exact tests, and the faces' bounds as
// affine functions of the ray parameters.
#ifndef HvrRasterizeDetail_h
#define HvrRasterizeDetail_h

#include "HvrRasterize.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hvr
{
namespace detail
{
constexpr double Inf = std::numeric_limits<double>::infinity();

// Smallest k in [lo, hi] with depth(k) >= z (hi + 1 if none), exact w.r.t. Depth().
inline int64_t FirstAtOrAfter(const DepthSampling& ds, double z, int64_t lo, int64_t hi)
{
  if (!(z > ds.Depth(lo)))
  {
    return z <= ds.Depth(lo) ? lo : hi + 1; // NaN: none
  }
  if (z > ds.Depth(hi))
  {
    return hi + 1;
  }
  int64_t k = static_cast<int64_t>(std::ceil((z - ds.Begin) / ds.Step - 0.5));
  k = std::min(std::max(k, lo), hi);
  while (k < hi && ds.Depth(k) < z)
  {
    ++k;
  }
  while (k > lo && ds.Depth(k - 1) >= z)
  {
    --k;
  }
  return k;
}

// Largest k in [lo, hi] with depth(k) <= z (lo - 1 if none).
inline int64_t LastAtOrBefore(const DepthSampling& ds, double z, int64_t lo, int64_t hi)
{
  if (!(z < ds.Depth(hi)))
  {
    return z >= ds.Depth(hi) ? hi : lo - 1;
  }
  if (z < ds.Depth(lo))
  {
    return lo - 1;
  }
  int64_t k = static_cast<int64_t>(std::floor((z - ds.Begin) / ds.Step - 0.5));
  k = std::min(std::max(k, lo), hi);
  while (k > lo && ds.Depth(k) > z)
  {
    --k;
  }
  while (k < hi && ds.Depth(k + 1) <= z)
  {
    ++k;
  }
  return k;
}

// The depths bounding one pixel's ray inside a cell: possibly inside in [PLo, PHi], surely
// inside in [SLo, SHi] (empty if SLo > SHi).
struct RayBounds
{
  double PLo = -Inf, PHi = Inf, SLo = -Inf, SHi = Inf;
};

// The segments of one pixel from its ray bounds: samples in the sure range are inside, the
// others of the possible range are decided by the exact test.
inline void EmitPixel(const View& view,
  const DepthSampling& ds,
  const TetSetup& t,
  int px,
  int py,
  const RayBounds& r,
  int64_t lo,
  int64_t hi,
  uint32_t local,
  std::vector<Segment>& out,
  int64_t& exactTests)
{
  if (!(r.PLo <= r.PHi) || lo > hi)
  {
    return;
  }
  const int64_t kpLo = FirstAtOrAfter(ds, r.PLo, lo, hi);
  const int64_t kpHi = LastAtOrBefore(ds, r.PHi, lo, hi);
  if (kpLo > kpHi)
  {
    return;
  }
  int64_t ksLo = 1, ksHi = 0;
  if (r.SLo <= r.SHi)
  {
    ksLo = FirstAtOrAfter(ds, r.SLo, kpLo, kpHi);
    ksHi = LastAtOrBefore(ds, r.SHi, kpLo, kpHi);
  }
  const bool ortho = view.Parallel();
  const double a = view.RayA(px), b = view.RayB(py);
  auto exact = [&](int64_t k)
  {
    ++exactTests;
    const double z = ds.Depth(k);
    const double p[3] = { ortho ? a : a * z, ortho ? b : b * z, z };
    return t.ExactInside(p);
  };
  // Scalar along the ray, linear in the view depth.
  auto emit = [&](int64_t first, int64_t last)
  {
    double s0, slope;
    if (t.Constant)
    {
      s0 = t.Value;
      slope = 0;
    }
    else if (ortho)
    {
      const double base = t.SC + t.G[0] * a + t.G[1] * b;
      s0 = base + t.G[2] * ds.Depth(first);
      slope = t.G[2] * ds.Step;
    }
    else
    {
      const double g = t.G[0] * a + t.G[1] * b + t.G[2];
      s0 = t.SC + g * ds.Depth(first);
      slope = g * ds.Step;
    }
    Segment& g = out.emplace_back(); // field by field: no store-forwarding stall
    g.Pixel = local;
    g.First = static_cast<int32_t>(first);
    g.Last = static_cast<int32_t>(last);
    g.Value = static_cast<float>(s0);
    g.Slope = static_cast<float>(slope);
  };
  int64_t run = -1; // first sample of the run of inside samples being built
  auto decide = [&](int64_t k, bool inside)
  {
    if (inside && run < 0)
    {
      run = k;
    }
    else if (!inside && run >= 0)
    {
      emit(run, k - 1);
      run = -1;
    }
  };
  const bool sure = ksLo <= ksHi;
  const int64_t edge0 = sure ? ksLo - 1 : kpHi;
  for (int64_t k = kpLo; k <= edge0; ++k)
  {
    decide(k, exact(k));
  }
  if (sure)
  {
    decide(ksLo, true);
    for (int64_t k = ksHi + 1; k <= kpHi; ++k)
    {
      decide(k, exact(k));
    }
  }
  if (run >= 0)
  {
    emit(run, kpHi);
  }
}

// One face's bound on the ray as an affine function of the pixel: the bound is
// Ca a + Cb b + C1 (a, b the ray parameters) on w = 1/z (perspective) or on z (parallel).
// Kind: +1 the bound is an upper bound, -1 a lower bound, 0 no bound but a condition on the
// sign of Ca a + Cb b + C1 (> 0, or >= 0 for the possible range), +2 the face rejects or
// accepts every pixel as given by Always.
struct AffineBound
{
  double Ca, Cb, C1;
  int Kind;
};

// Perspective: inside (beyond +-delta) iff h1 z > D +- delta with h1 = n . (a, b, 1); in
// w = 1/z > 0 that is (D +- delta) w < h1: an upper bound on w if D +- delta > 0, a lower
// bound if it is negative, and h1 > 0 if it is zero.
inline AffineBound PerspectiveBound(const double n[3], double den)
{
  if (den == 0)
  {
    return { n[0], n[1], n[2], 0 };
  }
  const double inv = 1.0 / den;
  return { n[0] * inv, n[1] * inv, n[2] * inv, den > 0 ? 1 : -1 };
}

// Parallel: inside iff n2 z > D +- delta - n0 a - n1 b: a bound on z, lower if n2 > 0,
// upper if n2 < 0; n2 == 0: the condition n0 a + n1 b - (D +- delta) > 0.
inline AffineBound ParallelBound(const double n[3], double rhs)
{
  if (n[2] == 0)
  {
    return { n[0], n[1], -rhs, 0 };
  }
  const double inv = 1.0 / n[2];
  return { -n[0] * inv, -n[1] * inv, rhs * inv, n[2] > 0 ? -1 : 1 };
}

// The largest absolute view coordinate of the cell's vertices (the radius Delta is proven for).
inline double CellRadius(const TetSetup& t)
{
  double r = 0;
  for (const auto& v : t.V)
  {
    r = std::max(r, std::max(std::fabs(v[0]), std::max(std::fabs(v[1]), std::fabs(v[2]))));
  }
  return r;
}

// The exact integration's test of a face whose plane contains the rays' direction (Kind 0:
// parallel to the rays in parallel projection, through the eye in perspective): the ray is on
// the face's inner side iff v = Ca a + Cb b + C1 > 0, the plane function at the ray's point
// P = (a, b, z) (parallel; any z) or (a, b, 1) (perspective). Within its rounding (Delta, for
// points within the cell's radius r, scaled by |P| / r beyond) the sign is decided exactly,
// with the sampled mode's symbolic perturbation (HvrPredicates.h), so that a ray lying in a
// face shared by two cells (the faces of an axis-aligned mesh seen along an axis, a face
// plane through the eye) is taken by exactly one of them; by the sign of v alone, it was
// taken by neither, a hole along every such face.
inline bool GrazesFace(const TetSetup& t, int f, double r, bool ortho, double a, double b, double v)
{
  const double R = std::max(std::max(std::fabs(a), std::fabs(b)), ortho ? 0.0 : 1.0);
  return std::fabs(v) <= t.Delta[f] * std::max(1.0, R / r);
}

inline bool RayInsideFaceExactly(const TetSetup& t, int f, bool ortho, double a, double b)
{
  const double* v0 = t.V[geometry::FaceVerts[f][0]];
  const double p[3] = { a, b, ortho ? v0[2] : 1.0 };
  return Orient3DPerturbed(v0, t.V[geometry::FaceVerts[f][1]], t.V[geometry::FaceVerts[f][2]], p) >
    0;
}

// The sure (plane function > +Delta) and possible (> -Delta) bounds of the four faces.
inline void FaceBounds(const TetSetup& t, bool ortho, AffineBound sure[4], AffineBound maybe[4])
{
  for (int f = 0; f < 4; ++f)
  {
    const double D = t.D[f], delta = t.Delta[f];
    sure[f] = ortho ? ParallelBound(t.N[f], D + delta) : PerspectiveBound(t.N[f], D + delta);
    maybe[f] = ortho ? ParallelBound(t.N[f], D - delta) : PerspectiveBound(t.N[f], D - delta);
  }
}
} // namespace detail
} // namespace hvr

#endif
