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
  // The estimate only has to be within one of the answer: a product instead of a division.
  auto k = hn::Ceil(hn::Sub(hn::Mul(hn::Sub(z, begin), hn::Set(d, 1.0 / ds.Step)), half));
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
  auto k = hn::Floor(hn::Sub(hn::Mul(hn::Sub(z, begin), hn::Set(d, 1.0 / ds.Step)), half));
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
  const hn::Rebind<int32_t, decltype(d)> di;
  constexpr size_t MaxLanes = HWY_MAX_BYTES / sizeof(double);
  const int lanes = static_cast<int>(hn::Lanes(d));
  const bool ortho = view.Parallel();
  AffineBound sure[4], maybe[4];
  detail::FaceBounds(t, ortho, sure, maybe);
  constexpr double Inf = std::numeric_limits<double>::infinity();
  HWY_ALIGN double pLoS[MaxLanes], pHiS[MaxLanes], sLoS[MaxLanes], sHiS[MaxLanes];
  HWY_ALIGN double kpLoS[MaxLanes], kpHiS[MaxLanes], hiS[MaxLanes], s0S[MaxLanes], slopeS[MaxLanes];
  const auto inf = hn::Set(d, Inf), zero = hn::Zero(d), one = hn::Set(d, 1.0);
  const auto lo = hn::Set(d, static_cast<double>(cell.K0));
  const auto k1 = hn::Set(d, static_cast<double>(cell.K1));
  const auto begin = hn::Set(d, ds.Begin), step = hn::Set(d, ds.Step), half = hn::Set(d, 0.5);
  for (int py = cell.Y0; py <= cell.Y1; ++py)
  {
    const double b = tile.RayB[py];
    // Per face, the part of the bound that is constant along the row.
    double rowMaybe[4], rowSure[4];
    for (int f = 0; f < 4; ++f)
    {
      rowMaybe[f] = maybe[f].Cb * b + maybe[f].C1;
      rowSure[f] = sure[f].Cb * b + sure[f].C1;
    }
    const int rowStart = (py - tile.Y0) * tile.W - tile.X0; // + px: the tile pixel
    for (int x0 = cell.X0; x0 <= cell.X1; x0 += lanes)
    {
      // The lanes' rays (the tables are padded by a vector) and sample ranges.
      const auto valid = hn::FirstN(d, static_cast<size_t>(cell.X1 - x0 + 1));
      const auto a = hn::LoadU(d, tile.RayA + x0);
      const auto hi = hn::Min(k1, hn::PromoteTo(d, hn::LoadU(di, tile.LastSample + rowStart + x0)));
      auto possible = hn::And(valid, hn::Le(lo, hi));
      if (hn::AllFalse(d, possible))
      {
        continue;
      }
      // The faces' bounds on u (w = 1/z, or z).
      auto pLo = ortho ? hn::Set(d, -Inf) : zero, pHi = inf, sLo = pLo, sHi = inf;
      auto certain = possible;
      for (int f = 0; f < 4; ++f)
      {
        const auto vm = hn::Add(hn::Mul(hn::Set(d, maybe[f].Ca), a), hn::Set(d, rowMaybe[f]));
        if (maybe[f].Kind > 0)
        {
          pHi = hn::Min(pHi, vm);
        }
        else if (maybe[f].Kind < 0)
        {
          pLo = hn::Max(pLo, vm);
        }
        else
        {
          possible = hn::And(possible, hn::Ge(vm, zero));
        }
        const auto vs = hn::Add(hn::Mul(hn::Set(d, sure[f].Ca), a), hn::Set(d, rowSure[f]));
        if (sure[f].Kind > 0)
        {
          sHi = hn::Min(sHi, vs);
        }
        else if (sure[f].Kind < 0)
        {
          sLo = hn::Max(sLo, vs);
        }
        else
        {
          certain = hn::And(certain, hn::Gt(vs, zero));
        }
      }
      possible = hn::And(possible, hn::Le(pLo, pHi));
      if (hn::AllFalse(d, possible))
      {
        continue;
      }
      certain = hn::And(certain, hn::Lt(sLo, sHi));
      // The possible depth range (for perspective z = 1 / w: the upper bound on w is the
      // lower one on z) and its samples.
      const auto zpLo = ortho ? pLo : hn::Div(one, pHi);
      const auto zpHi = ortho ? pHi : hn::IfThenElse(hn::Gt(pLo, zero), hn::Div(one, pLo), inf);
      auto kpLo = FirstAtOrAfter(d, ds, zpLo, lo, hi);
      auto kpHi = LastAtOrBefore(d, ds, zpHi, lo, hi);
      possible = hn::And(possible, hn::Le(kpLo, kpHi));
      if (hn::AllFalse(d, possible))
      {
        continue;
      }
      const auto depth0 = hn::Add(begin, hn::Mul(hn::Add(kpLo, half), step));
      const auto depth1 = hn::Add(begin, hn::Mul(hn::Add(kpHi, half), step));
      // Clean: the first and the last possible sample are surely inside (in the sure range,
      // strictly), so every sample between is; tested by products, not divisions (a
      // product's rounding is 1e-16 relative, the sure range's margin Delta 1e-12 relative).
      const auto clean = ortho ? hn::And(certain, hn::And(hn::Gt(depth0, sLo), hn::Lt(depth1, sHi)))
                               : hn::And(certain,
                                   hn::And(hn::Gt(hn::Mul(depth0, sHi), one),
                                     hn::Or(hn::Le(sLo, zero), hn::Lt(hn::Mul(depth1, sLo), one))));
      // Scalar at the first sample and its slope, as EmitPixel computes them.
      hn::Vec<decltype(d)> s0, slope;
      if (t.Constant)
      {
        s0 = hn::Set(d, static_cast<double>(t.Value));
        slope = zero;
      }
      else if (ortho)
      {
        const auto baseS = hn::Add(
          hn::Add(hn::Set(d, t.SC), hn::Mul(hn::Set(d, t.G[0]), a)), hn::Set(d, t.G[1] * b));
        s0 = hn::Add(baseS, hn::Mul(hn::Set(d, t.G[2]), depth0));
        slope = hn::Set(d, t.G[2] * ds.Step);
      }
      else
      {
        const auto g = hn::Add(
          hn::Add(hn::Mul(hn::Set(d, t.G[0]), a), hn::Set(d, t.G[1] * b)), hn::Set(d, t.G[2]));
        s0 = hn::Add(hn::Set(d, t.SC), hn::Mul(g, depth0));
        slope = hn::Mul(g, step);
      }
      hn::Store(kpLo, d, kpLoS);
      hn::Store(kpHi, d, kpHiS);
      hn::Store(s0, d, s0S);
      hn::Store(slope, d, slopeS);
      // Clean lanes emit their segment; the others of `possible` go to the exact tests.
      uint8_t cleanBits[8] = { 0 }, possibleBits[8] = { 0 };
      hn::StoreMaskBits(d, clean, cleanBits);
      hn::StoreMaskBits(d, possible, possibleBits);
      const uint64_t cm = cleanBits[0] | (static_cast<uint64_t>(cleanBits[1]) << 8);
      const uint64_t pm = possibleBits[0] | (static_cast<uint64_t>(possibleBits[1]) << 8);
      for (uint64_t m = cm & pm; m; m &= m - 1)
      {
        const int l = __builtin_ctzll(m);
        // Field by field into place: a Segment built on the stack and copied stalls on store
        // forwarding (measured: a fifth of this function's time).
        Segment& g = out.emplace_back();
        g.Pixel = static_cast<uint32_t>(rowStart + x0 + l);
        g.First = static_cast<int32_t>(kpLoS[l]);
        g.Last = static_cast<int32_t>(kpHiS[l]);
        g.Value = static_cast<float>(s0S[l]);
        g.Slope = static_cast<float>(slopeS[l]);
      }
      const uint64_t rest = pm & ~cm;
      if (rest)
      {
        // Samples near a face: the sure range in depth, and the exact tests.
        hn::Store(zpLo, d, pLoS);
        hn::Store(zpHi, d, pHiS);
        hn::Store(
          hn::IfThenElse(certain, sLo, hn::Set(d, std::numeric_limits<double>::quiet_NaN())),
          d,
          sLoS);
        hn::Store(sHi, d, sHiS);
        hn::Store(hi, d, hiS);
        for (uint64_t m = rest; m; m &= m - 1)
        {
          const int l = __builtin_ctzll(m);
          detail::RayBounds r;
          r.PLo = pLoS[l];
          r.PHi = pHiS[l];
          if (std::isnan(sLoS[l]))
          {
            r.SLo = Inf; // nothing is sure
          }
          else if (ortho)
          {
            r.SLo = sLoS[l];
            r.SHi = sHiS[l];
          }
          else
          {
            r.SLo = 1.0 / sHiS[l];
            r.SHi = sLoS[l] > 0 ? 1.0 / sLoS[l] : Inf;
          }
          detail::EmitPixel(view,
            ds,
            t,
            x0 + l,
            py,
            r,
            cell.K0,
            static_cast<int64_t>(hiS[l]),
            static_cast<uint32_t>(rowStart + x0 + l),
            out,
            exactTests);
        }
      }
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
