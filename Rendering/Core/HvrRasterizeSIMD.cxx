// RasterizeCell: the SIMD rasterizer (HvrRasterize.h), compiled for several instruction sets
// by Highway's foreach_target and chosen at run time. The pixels of the cell's bounds are
// taken a vector at a time (row-major, rows packed into the lanes when the cell is narrow):
// the faces' bounds are affine in the ray parameters (in 1/z for perspective, in z for
// parallel projection, set up once per cell), the possible and sure depth ranges become
// sample indices exactly as DepthSampling's, and a pixel whose two ranges agree emits its
// segment directly; one with samples between them goes to the exact tests (EmitPixel).
#include "HvrRasterize.h"

#include "HvrRasterizeDetail.h"

#include <cmath>
#include <limits>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "HvrRasterizeSIMD.cxx"
#include "hwy/foreach_target.h" // IWYU pragma: keep

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace hvr
{
namespace HWY_NAMESPACE
{
namespace hn = hwy::HWY_NAMESPACE;
using detail::AffineBound;

// Smallest k in [lo, hi] with Depth(k) >= z (hi + 1 if none), lane by lane, for finite or
// +-infinite z: a rounded estimate corrected by one step each way against Depth() itself.
template<class D, class V>
HWY_INLINE V FirstAtOrAfter(D d, const DepthSampling& ds, V z, V lo, V hi)
{
  const auto begin = hn::Set(d, ds.Begin), step = hn::Set(d, ds.Step), half = hn::Set(d, 0.5);
  auto k = hn::Ceil(hn::Sub(hn::Div(hn::Sub(z, begin), step), half));
  k = hn::Min(hn::Max(k, lo), hn::Add(hi, hn::Set(d, 1.0)));
  const auto depth = hn::Add(begin, hn::Mul(hn::Add(k, half), step));
  k = hn::IfThenElse(hn::And(hn::Le(k, hi), hn::Lt(depth, z)), hn::Add(k, hn::Set(d, 1.0)), k);
  const auto before = hn::Add(begin, hn::Mul(hn::Sub(k, half), step));
  return hn::IfThenElse(hn::And(hn::Gt(k, lo), hn::Ge(before, z)), hn::Sub(k, hn::Set(d, 1.0)), k);
}

// Largest k in [lo, hi] with Depth(k) <= z (lo - 1 if none).
template<class D, class V>
HWY_INLINE V LastAtOrBefore(D d, const DepthSampling& ds, V z, V lo, V hi)
{
  const auto begin = hn::Set(d, ds.Begin), step = hn::Set(d, ds.Step), half = hn::Set(d, 0.5);
  auto k = hn::Floor(hn::Sub(hn::Div(hn::Sub(z, begin), step), half));
  k = hn::Min(hn::Max(k, hn::Sub(lo, hn::Set(d, 1.0))), hi);
  const auto depth = hn::Add(begin, hn::Mul(hn::Add(k, half), step));
  k = hn::IfThenElse(hn::And(hn::Ge(k, lo), hn::Gt(depth, z)), hn::Sub(k, hn::Set(d, 1.0)), k);
  const auto after = hn::Add(begin, hn::Mul(hn::Add(k, hn::Set(d, 1.5)), step));
  return hn::IfThenElse(hn::And(hn::Lt(k, hi), hn::Le(after, z)), hn::Add(k, hn::Set(d, 1.0)), k);
}

void RasterizeCellSIMD(const View& view,
  const DepthSampling& ds,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  std::vector<Segment>& out,
  int64_t& exactTests)
{
  const hn::ScalableTag<double> d;
  constexpr size_t MaxLanes = HWY_MAX_BYTES / sizeof(double);
  const size_t lanes = hn::Lanes(d);
  const bool ortho = view.Parallel();
  AffineBound sure[4], maybe[4];
  detail::FaceBounds(t, ortho, sure, maybe);
  constexpr double Inf = std::numeric_limits<double>::infinity();
  const int w = cell.X1 - cell.X0 + 1, h = cell.Y1 - cell.Y0 + 1;
  const int64_t count = static_cast<int64_t>(w) * h;
  HWY_ALIGN double av[MaxLanes], bv[MaxLanes], lov[MaxLanes], hiv[MaxLanes];
  HWY_ALIGN double pLoS[MaxLanes], pHiS[MaxLanes], sLoS[MaxLanes], sHiS[MaxLanes];
  HWY_ALIGN double kpLoS[MaxLanes], kpHiS[MaxLanes], ksLoS[MaxLanes], ksHiS[MaxLanes];
  HWY_ALIGN double s0S[MaxLanes], slopeS[MaxLanes];
  int px[MaxLanes], py[MaxLanes];
  uint32_t local[MaxLanes];
  const double zInit = ortho ? -Inf : 0.0;
  for (int64_t base = 0; base < count; base += static_cast<int64_t>(lanes))
  {
    // The lanes' pixels and sample ranges.
    size_t n = 0;
    for (size_t l = 0; l < lanes && base + static_cast<int64_t>(l) < count; ++l)
    {
      const int64_t i = base + static_cast<int64_t>(l);
      px[n] = cell.X0 + static_cast<int>(i % w);
      py[n] = cell.Y0 + static_cast<int>(i / w);
      local[n] = static_cast<uint32_t>((py[n] - tile.Y0) * tile.W + (px[n] - tile.X0));
      const int64_t hi = std::min<int64_t>(cell.K1, tile.LastSample[local[n]]);
      if (cell.K0 > hi)
      {
        continue; // this ray takes no sample of the cell
      }
      av[n] = tile.RayA[px[n]];
      bv[n] = tile.RayB[py[n]];
      lov[n] = static_cast<double>(cell.K0);
      hiv[n] = static_cast<double>(hi);
      ++n;
    }
    if (n == 0)
    {
      continue;
    }
    for (size_t l = n; l < lanes; ++l)
    {
      av[l] = av[0];
      bv[l] = bv[0];
      lov[l] = 1.0;
      hiv[l] = 0.0; // an empty range
    }
    const auto a = hn::Load(d, av), b = hn::Load(d, bv);
    // The faces' bounds on u (w = 1/z, or z).
    auto pLo = hn::Set(d, zInit), pHi = hn::Set(d, Inf), sLo = pLo, sHi = pHi;
    auto possible = hn::Lt(hn::Load(d, lov), hn::Add(hn::Load(d, hiv), hn::Set(d, 0.5)));
    auto certain = possible;
    for (int f = 0; f < 4; ++f)
    {
      const AffineBound& m = maybe[f];
      const auto vm = hn::Add(
        hn::Add(hn::Mul(hn::Set(d, m.Ca), a), hn::Mul(hn::Set(d, m.Cb), b)), hn::Set(d, m.C1));
      if (m.Kind > 0)
      {
        pHi = hn::Min(pHi, vm);
      }
      else if (m.Kind < 0)
      {
        pLo = hn::Max(pLo, vm);
      }
      else
      {
        possible = hn::And(possible, hn::Ge(vm, hn::Zero(d)));
      }
      const AffineBound& s = sure[f];
      const auto vs = hn::Add(
        hn::Add(hn::Mul(hn::Set(d, s.Ca), a), hn::Mul(hn::Set(d, s.Cb), b)), hn::Set(d, s.C1));
      if (s.Kind > 0)
      {
        sHi = hn::Min(sHi, vs);
      }
      else if (s.Kind < 0)
      {
        sLo = hn::Max(sLo, vs);
      }
      else
      {
        certain = hn::And(certain, hn::Gt(vs, hn::Zero(d)));
      }
    }
    possible = hn::And(possible, hn::Le(pLo, pHi));
    if (hn::AllFalse(d, possible))
    {
      continue;
    }
    certain = hn::And(certain, hn::Lt(sLo, sHi));
    // Depth ranges: for perspective z = 1 / w, the upper bound on w is the lower one on z.
    hn::Vec<decltype(d)> zpLo, zpHi, zsLo, zsHi;
    const auto inf = hn::Set(d, Inf), zero = hn::Zero(d), one = hn::Set(d, 1.0);
    if (ortho)
    {
      zpLo = pLo;
      zpHi = pHi;
      zsLo = hn::IfThenElse(certain, sLo, inf);
      zsHi = sHi;
    }
    else
    {
      zpLo = hn::Div(one, pHi);
      zpHi = hn::IfThenElse(hn::Gt(pLo, zero), hn::Div(one, pLo), inf);
      zsLo = hn::IfThenElse(certain, hn::Div(one, sHi), inf);
      zsHi = hn::IfThenElse(hn::Gt(sLo, zero), hn::Div(one, sLo), inf);
    }
    const auto lo = hn::Load(d, lov), hi = hn::Load(d, hiv);
    const auto kpLo = FirstAtOrAfter(d, ds, zpLo, lo, hi);
    const auto kpHi = LastAtOrBefore(d, ds, zpHi, lo, hi);
    const auto ksLo = FirstAtOrAfter(d, ds, zsLo, kpLo, kpHi);
    const auto ksHi = LastAtOrBefore(d, ds, zsHi, kpLo, kpHi);
    // Scalar at the first sample and its slope, as EmitPixel computes them.
    const auto depth0 =
      hn::Add(hn::Set(d, ds.Begin), hn::Mul(hn::Add(kpLo, hn::Set(d, 0.5)), hn::Set(d, ds.Step)));
    hn::Vec<decltype(d)> s0, slope;
    if (t.Constant)
    {
      s0 = hn::Set(d, static_cast<double>(t.Value));
      slope = zero;
    }
    else if (ortho)
    {
      const auto baseS = hn::Add(
        hn::Add(hn::Set(d, t.SC), hn::Mul(hn::Set(d, t.G[0]), a)), hn::Mul(hn::Set(d, t.G[1]), b));
      s0 = hn::Add(baseS, hn::Mul(hn::Set(d, t.G[2]), depth0));
      slope = hn::Set(d, t.G[2] * ds.Step);
    }
    else
    {
      const auto g =
        hn::Add(hn::Add(hn::Mul(hn::Set(d, t.G[0]), a), hn::Mul(hn::Set(d, t.G[1]), b)),
          hn::Set(d, t.G[2]));
      s0 = hn::Add(hn::Set(d, t.SC), hn::Mul(g, depth0));
      slope = hn::Mul(g, hn::Set(d, ds.Step));
    }
    hn::Store(hn::IfThenElse(possible, kpLo, one), d, kpLoS);
    hn::Store(hn::IfThenElse(possible, kpHi, zero), d, kpHiS);
    hn::Store(ksLo, d, ksLoS);
    hn::Store(ksHi, d, ksHiS);
    hn::Store(s0, d, s0S);
    hn::Store(slope, d, slopeS);
    hn::Store(zpLo, d, pLoS);
    hn::Store(zpHi, d, pHiS);
    hn::Store(zsLo, d, sLoS);
    hn::Store(zsHi, d, sHiS);
    for (size_t l = 0; l < n; ++l)
    {
      if (kpLoS[l] > kpHiS[l])
      {
        continue;
      }
      if (ksLoS[l] == kpLoS[l] && ksHiS[l] == kpHiS[l])
      {
        // Field by field into place: a whole Segment built on the stack and copied stalls on
        // store forwarding (measured: a fifth of this function's time).
        Segment& g = out.emplace_back();
        g.Pixel = local[l];
        g.First = static_cast<int32_t>(kpLoS[l]);
        g.Last = static_cast<int32_t>(kpHiS[l]);
        g.Value = static_cast<float>(s0S[l]);
        g.Slope = static_cast<float>(slopeS[l]);
        continue;
      }
      detail::RayBounds r;
      r.PLo = pLoS[l];
      r.PHi = pHiS[l];
      r.SLo = sLoS[l];
      r.SHi = sHiS[l];
      detail::EmitPixel(view,
        ds,
        t,
        px[l],
        py[l],
        r,
        static_cast<int64_t>(lov[l]),
        static_cast<int64_t>(hiv[l]),
        local[l],
        out,
        exactTests);
    }
  }
}
} // namespace HWY_NAMESPACE
} // namespace hvr
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace hvr
{
HWY_EXPORT(RasterizeCellSIMD);

void RasterizeCell(const View& view,
  const DepthSampling& depth,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  std::vector<Segment>& out,
  int64_t& exactTests)
{
  HWY_DYNAMIC_DISPATCH(RasterizeCellSIMD)(view, depth, t, cell, tile, out, exactTests);
}
} // namespace hvr
#endif
