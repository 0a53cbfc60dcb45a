// RasterizeCell: the SIMD rasterizer (HvrRasterize.h), compiled for several instruction sets
// by Highway's foreach_target and chosen at run time. The pixels of the cell's bounds are
// taken a vector at a time (row-major, rows packed into the lanes when the cell is narrow):
// the faces' bounds are affine in the ray parameters (in 1/z for perspective, in z for
// parallel projection, set up once per cell), the possible and sure depth ranges become
// sample indices exactly as DepthSampling's, and a pixel whose two ranges agree emits its
// segment directly; one with samples between them goes to the exact tests (EmitPixel).
// RasterizeCellExact: the same for the exact integration's pieces of ray (the faces' bounds
// without margins, no samples to decide), computing what RasterizeCellExactReference does
// operation for operation, so the pieces are the same to the bit.
#include "HvrRasterize.h"

#include "HvrRasterizeDetail.h"

#include <algorithm>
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

// The faces' bounds of a vector of pixels on one row: possible range [PLo, PHi] and sure range
// [SLo, SHi] on u (w = 1/z for perspective, z for parallel), `possible` the lanes whose ray
// may meet the cell, `certain` those with a non-empty sure range.
template<class D>
struct LaneBounds
{
  hn::Vec<D> PLo, PHi, SLo, SHi;
  hn::Mask<D> Possible, Certain;
};

// The per-cell constants of RasterizeCellSIMD: the faces' affine bounds.
struct CellBounds
{
  AffineBound Sure[4], Maybe[4];
  bool Ortho;
};

// Evaluates the four faces' bounds (rowMaybe, rowSure: their parts constant along the row).
template<class D, class V, class M>
HWY_INLINE LaneBounds<D> FaceRanges(D d,
  const CellBounds& c,
  const double rowMaybe[4],
  const double rowSure[4],
  V a,
  M possible)
{
  constexpr double Inf = std::numeric_limits<double>::infinity();
  const auto zero = hn::Zero(d);
  LaneBounds<D> r;
  r.PLo = c.Ortho ? hn::Set(d, -Inf) : zero;
  r.PHi = hn::Set(d, Inf);
  r.SLo = r.PLo;
  r.SHi = r.PHi;
  r.Certain = possible;
  for (int f = 0; f < 4; ++f)
  {
    const auto vm = hn::Add(hn::Mul(hn::Set(d, c.Maybe[f].Ca), a), hn::Set(d, rowMaybe[f]));
    if (c.Maybe[f].Kind > 0)
    {
      r.PHi = hn::Min(r.PHi, vm);
    }
    else if (c.Maybe[f].Kind < 0)
    {
      r.PLo = hn::Max(r.PLo, vm);
    }
    else
    {
      possible = hn::And(possible, hn::Ge(vm, zero));
    }
    const auto vs = hn::Add(hn::Mul(hn::Set(d, c.Sure[f].Ca), a), hn::Set(d, rowSure[f]));
    if (c.Sure[f].Kind > 0)
    {
      r.SHi = hn::Min(r.SHi, vs);
    }
    else if (c.Sure[f].Kind < 0)
    {
      r.SLo = hn::Max(r.SLo, vs);
    }
    else
    {
      r.Certain = hn::And(r.Certain, hn::Gt(vs, zero));
    }
  }
  r.Possible = hn::And(possible, hn::Le(r.PLo, r.PHi));
  r.Certain = hn::And(r.Certain, hn::Lt(r.SLo, r.SHi));
  return r;
}

// Per lane, what the emission reads back from the vectors.
struct LaneStore
{
  static constexpr size_t MaxLanes = HWY_MAX_BYTES / sizeof(double);
  HWY_ALIGN double KpLo[MaxLanes], KpHi[MaxLanes], S0[MaxLanes], Slope[MaxLanes];
  HWY_ALIGN double PLo[MaxLanes], PHi[MaxLanes], SLo[MaxLanes], SHi[MaxLanes], Hi[MaxLanes];
};

// The lanes' mask as bits (lane l: bit l).
template<class D, class M>
HWY_INLINE uint64_t MaskBits(D d, M m)
{
  uint8_t bits[8] = { 0 };
  hn::StoreMaskBits(d, m, bits);
  return bits[0] | (static_cast<uint64_t>(bits[1]) << 8);
}

// Clean lanes: the first and the last possible sample are surely inside (in the sure range,
// strictly), so every sample between is; tested by products, not divisions (a product's
// rounding is 1e-16 relative, the sure range's margin Delta 1e-12 relative).
template<class D, class V>
HWY_INLINE hn::Mask<D> CleanLanes(D d, bool ortho, const LaneBounds<D>& r, V depth0, V depth1)
{
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0);
  if (ortho)
  {
    return hn::And(r.Certain, hn::And(hn::Gt(depth0, r.SLo), hn::Lt(depth1, r.SHi)));
  }
  return hn::And(r.Certain,
    hn::And(hn::Gt(hn::Mul(depth0, r.SHi), one),
      hn::Or(hn::Le(r.SLo, zero), hn::Lt(hn::Mul(depth1, r.SLo), one))));
}

// Scalar at the first sample and its slope per sample, as EmitPixel computes them.
template<class D, class V>
HWY_INLINE void ScalarAtFirst(D d,
  const TetSetup& t,
  const DepthSampling& ds,
  bool ortho,
  double b,
  V a,
  V depth0,
  V& s0,
  V& slope)
{
  if (t.Constant)
  {
    s0 = hn::Set(d, static_cast<double>(t.Value));
    slope = hn::Zero(d);
  }
  else if (ortho)
  {
    const auto baseS =
      hn::Add(hn::Add(hn::Set(d, t.SC), hn::Mul(hn::Set(d, t.G[0]), a)), hn::Set(d, t.G[1] * b));
    s0 = hn::Add(baseS, hn::Mul(hn::Set(d, t.G[2]), depth0));
    slope = hn::Set(d, t.G[2] * ds.Step);
  }
  else
  {
    const auto g =
      hn::Add(hn::Add(hn::Mul(hn::Set(d, t.G[0]), a), hn::Set(d, t.G[1] * b)), hn::Set(d, t.G[2]));
    s0 = hn::Add(hn::Set(d, t.SC), hn::Mul(g, depth0));
    slope = hn::Mul(g, hn::Set(d, ds.Step));
  }
}

// The segments of the clean lanes `m`, straight from the stored vectors.
HWY_INLINE void EmitClean(uint64_t m, int pixel0, const LaneStore& s, std::vector<Segment>& out)
{
  for (; m; m &= m - 1)
  {
    const int l = __builtin_ctzll(m);
    // Field by field into place: a Segment built on the stack and copied stalls on store
    // forwarding (measured: a fifth of this function's time).
    Segment& g = out.emplace_back();
    g.Pixel = static_cast<uint32_t>(pixel0 + l);
    g.First = static_cast<int32_t>(s.KpLo[l]);
    g.Last = static_cast<int32_t>(s.KpHi[l]);
    g.Value = static_cast<float>(s.S0[l]);
    g.Slope = static_cast<float>(s.Slope[l]);
  }
}

// The lanes `m` with samples near a face: their sure range in depth, and the exact tests.
void EmitNearFaces(const View& view,
  const DepthSampling& ds,
  const TetSetup& t,
  const RasterCell& cell,
  uint64_t m,
  int x0,
  int py,
  int pixel0,
  const LaneStore& s,
  std::vector<Segment>& out,
  int64_t& exactTests)
{
  constexpr double Inf = std::numeric_limits<double>::infinity();
  const bool ortho = view.Parallel();
  for (; m; m &= m - 1)
  {
    const int l = __builtin_ctzll(m);
    detail::RayBounds r;
    r.PLo = s.PLo[l];
    r.PHi = s.PHi[l];
    if (std::isnan(s.SLo[l]))
    {
      r.SLo = Inf; // nothing is sure
    }
    else if (ortho)
    {
      r.SLo = s.SLo[l];
      r.SHi = s.SHi[l];
    }
    else
    {
      r.SLo = 1.0 / s.SHi[l];
      r.SHi = s.SLo[l] > 0 ? 1.0 / s.SLo[l] : Inf;
    }
    detail::EmitPixel(view,
      ds,
      t,
      x0 + l,
      py,
      r,
      cell.K0,
      static_cast<int64_t>(s.Hi[l]),
      static_cast<uint32_t>(pixel0 + l),
      out,
      exactTests);
  }
}

// One vector of pixels x0 .. x0 + lanes - 1 of row py (pixel0: the tile index of x0): their
// face bounds, sample ranges and segments.
template<class D>
HWY_INLINE void RasterizeLanes(D d,
  const View& view,
  const DepthSampling& ds,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  const CellBounds& c,
  const double rowMaybe[4],
  const double rowSure[4],
  int x0,
  int py,
  int pixel0,
  LaneStore& s,
  std::vector<Segment>& out,
  int64_t& exactTests)
{
  constexpr double Inf = std::numeric_limits<double>::infinity();
  const hn::Rebind<int32_t, D> di;
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0), half = hn::Set(d, 0.5);
  // The lanes' rays (the tables are padded by a vector) and sample ranges.
  const auto valid = hn::FirstN(d, static_cast<size_t>(cell.X1 - x0 + 1));
  const auto a = hn::LoadU(d, tile.RayA + x0);
  const auto lo = hn::Set(d, static_cast<double>(cell.K0));
  const auto hi = hn::Min(hn::Set(d, static_cast<double>(cell.K1)),
    hn::PromoteTo(d, hn::LoadU(di, tile.LastSample + pixel0)));
  const auto maybe = hn::And(valid, hn::Le(lo, hi));
  if (hn::AllFalse(d, maybe))
  {
    return;
  }
  const LaneBounds<D> r = FaceRanges(d, c, rowMaybe, rowSure, a, maybe);
  if (hn::AllFalse(d, r.Possible))
  {
    return;
  }
  // The possible depth range (for perspective z = 1 / w: the upper bound on w is the lower
  // one on z) and its samples.
  const auto zpLo = c.Ortho ? r.PLo : hn::Div(one, r.PHi);
  const auto zpHi =
    c.Ortho ? r.PHi : hn::IfThenElse(hn::Gt(r.PLo, zero), hn::Div(one, r.PLo), hn::Set(d, Inf));
  const auto kpLo = FirstAtOrAfter(d, ds, zpLo, lo, hi);
  const auto kpHi = LastAtOrBefore(d, ds, zpHi, lo, hi);
  const auto possible = hn::And(r.Possible, hn::Le(kpLo, kpHi));
  if (hn::AllFalse(d, possible))
  {
    return;
  }
  const auto begin = hn::Set(d, ds.Begin), step = hn::Set(d, ds.Step);
  const auto depth0 = hn::Add(begin, hn::Mul(hn::Add(kpLo, half), step));
  const auto depth1 = hn::Add(begin, hn::Mul(hn::Add(kpHi, half), step));
  const auto clean = CleanLanes(d, c.Ortho, r, depth0, depth1);
  hn::Vec<D> s0, slope;
  ScalarAtFirst(d, t, ds, c.Ortho, tile.RayB[py], a, depth0, s0, slope);
  hn::Store(kpLo, d, s.KpLo);
  hn::Store(kpHi, d, s.KpHi);
  hn::Store(s0, d, s.S0);
  hn::Store(slope, d, s.Slope);
  // Clean lanes emit their segment; the others of `possible` go to the exact tests.
  const uint64_t cm = MaskBits(d, clean), pm = MaskBits(d, possible);
  EmitClean(cm & pm, pixel0, s, out);
  const uint64_t rest = pm & ~cm;
  if (rest)
  {
    hn::Store(zpLo, d, s.PLo);
    hn::Store(zpHi, d, s.PHi);
    hn::Store(
      hn::IfThenElse(r.Certain, r.SLo, hn::Set(d, std::numeric_limits<double>::quiet_NaN())),
      d,
      s.SLo);
    hn::Store(r.SHi, d, s.SHi);
    hn::Store(hi, d, s.Hi);
    EmitNearFaces(view, ds, t, cell, rest, x0, py, pixel0, s, out, exactTests);
  }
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
  const int lanes = static_cast<int>(hn::Lanes(d));
  CellBounds c;
  c.Ortho = view.Parallel();
  detail::FaceBounds(t, c.Ortho, c.Sure, c.Maybe);
  LaneStore s;
  for (int py = cell.Y0; py <= cell.Y1; ++py)
  {
    const double b = tile.RayB[py];
    // Per face, the part of the bound that is constant along the row.
    double rowMaybe[4], rowSure[4];
    for (int f = 0; f < 4; ++f)
    {
      rowMaybe[f] = c.Maybe[f].Cb * b + c.Maybe[f].C1;
      rowSure[f] = c.Sure[f].Cb * b + c.Sure[f].C1;
    }
    const int rowStart = (py - tile.Y0) * tile.W - tile.X0; // + px: the tile pixel
    for (int x0 = cell.X0; x0 <= cell.X1; x0 += lanes)
    {
      RasterizeLanes(d,
        view,
        ds,
        t,
        cell,
        tile,
        c,
        rowMaybe,
        rowSure,
        x0,
        py,
        rowStart + x0,
        s,
        out,
        exactTests);
    }
  }
}

// RasterizeCellExactSIMD's per-cell constants: the faces' affine bounds (no margin) and the
// frame's depth range.
struct ExactCell
{
  AffineBound Face[4];
  bool Ortho;
  double ZBegin, ZEnd;
  double Radius; // detail::CellRadius
};

// The scalar at the entry depth zIn and its change per unit of view depth, as
// RasterizeCellExactReference computes them.
template<class D, class V>
HWY_INLINE void
ExactScalar(D d, const TetSetup& t, bool ortho, double b, V a, V zIn, V& s0, V& slope)
{
  const auto zero = hn::Zero(d);
  if (t.Constant)
  {
    s0 = hn::Set(d, static_cast<double>(t.Value));
    slope = zero;
  }
  else if (ortho)
  {
    s0 = hn::Add(
      hn::Add(hn::Add(hn::Set(d, t.SC), hn::Mul(hn::Set(d, t.G[0]), a)), hn::Set(d, t.G[1] * b)),
      hn::Mul(hn::Set(d, t.G[2]), zIn));
    slope = hn::Set(d, t.G[2]);
  }
  else
  {
    slope =
      hn::Add(hn::Add(hn::Mul(hn::Set(d, t.G[0]), a), hn::Set(d, t.G[1] * b)), hn::Set(d, t.G[2]));
    s0 = hn::Add(hn::Set(d, t.SC), hn::Mul(slope, zIn));
  }
}

// The pieces of the lanes `m`, from the stored vectors (KpLo: the slab, PLo, PHi: the depths).
HWY_INLINE void EmitExact(uint64_t m,
  int pixel0,
  const LaneStore& s,
  std::vector<ExactSegment>& out)
{
  for (; m; m &= m - 1)
  {
    const int l = __builtin_ctzll(m);
    ExactSegment& e = out.emplace_back();
    e.Pixel = static_cast<uint32_t>(pixel0 + l);
    e.First = static_cast<int32_t>(s.KpLo[l]);
    e.ZIn = static_cast<float>(s.PLo[l]);
    e.ZOut = static_cast<float>(s.PHi[l]);
    e.Value = static_cast<float>(s.S0[l]);
    e.Slope = static_cast<float>(s.Slope[l]);
  }
}

// The exact pieces of one vector of pixels (as RasterizeCellExactReference, operation for
// operation: std::min(x, v) is v < x ? v : x, std::max(x, v) is x < v ? v : x). rowB: Cb b
// of each face.
template<class D>
HWY_INLINE void RasterizeExactLanes(D d,
  const DepthSampling& ds,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  const ExactCell& c,
  const float* lastDepth,
  const double rowB[4],
  double b,
  int x0,
  int pixel0,
  LaneStore& s,
  std::vector<ExactSegment>& out)
{
  constexpr double Inf = std::numeric_limits<double>::infinity();
  const hn::Rebind<int32_t, D> di;
  const hn::Rebind<float, D> df;
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0), inf = hn::Set(d, Inf);
  const size_t n = std::min<size_t>(hn::Lanes(d), static_cast<size_t>(cell.X1 - x0 + 1));
  const auto a = hn::LoadU(d, tile.RayA + x0);
  auto meets = hn::And(
    hn::FirstN(d, n), hn::Ge(hn::PromoteTo(d, hn::LoadU(di, tile.LastSample + pixel0)), zero));
  if (hn::AllFalse(d, meets))
  {
    return; // the rays are done
  }
  auto lo = c.Ortho ? hn::Neg(inf) : zero, hi = inf;
  for (int f = 0; f < 4; ++f)
  {
    const auto v = hn::Add(
      hn::Add(hn::Mul(hn::Set(d, c.Face[f].Ca), a), hn::Set(d, rowB[f])), hn::Set(d, c.Face[f].C1));
    if (c.Face[f].Kind > 0)
    {
      hi = hn::IfThenElse(hn::Lt(v, hi), v, hi);
    }
    else if (c.Face[f].Kind < 0)
    {
      lo = hn::IfThenElse(hn::Lt(lo, v), v, lo);
    }
    else
    {
      // As detail::GrazesFace: within the rounding of v, the exact test lane by lane.
      auto inside = hn::Gt(v, zero);
      const auto R =
        hn::Max(hn::Max(hn::Abs(a), hn::Set(d, std::fabs(b))), hn::Set(d, c.Ortho ? 0.0 : 1.0));
      const auto bound =
        hn::Mul(hn::Set(d, t.Delta[f]), hn::Max(one, hn::Div(R, hn::Set(d, c.Radius))));
      const uint64_t graze = MaskBits(d, hn::And(meets, hn::Le(hn::Abs(v), bound)));
      if (graze)
      {
        HWY_ALIGN double av[LaneStore::MaxLanes], in[LaneStore::MaxLanes];
        hn::Store(a, d, av);
        hn::Store(hn::IfThenElseZero(inside, one), d, in);
        for (size_t l = 0; l < hn::Lanes(d); ++l)
        {
          if (graze >> l & 1)
          {
            in[l] = detail::RayInsideFaceExactly(t, f, c.Ortho, av[l], b) ? 1.0 : 0.0;
          }
        }
        inside = hn::Gt(hn::Load(d, in), zero);
      }
      meets = hn::And(meets, inside);
    }
  }
  meets = hn::And(meets, hn::Lt(lo, hi));
  if (hn::AllFalse(d, meets))
  {
    return;
  }
  auto zIn = c.Ortho ? lo : hn::Div(one, hi);
  auto zOut = c.Ortho ? hi : hn::IfThenElse(hn::Gt(lo, zero), hn::Div(one, lo), inf);
  const auto zBegin = hn::Set(d, c.ZBegin), zEnd = hn::Set(d, c.ZEnd);
  zIn = hn::IfThenElse(hn::Lt(zIn, zBegin), zBegin, zIn);
  zOut = hn::IfThenElse(hn::Lt(zEnd, zOut), zEnd, zOut);
  if (lastDepth)
  {
    // Only the valid lanes may be read: lastDepth has no padding.
    HWY_ALIGN float part[LaneStore::MaxLanes];
    const float* src = lastDepth + pixel0;
    if (n < hn::Lanes(d))
    {
      std::fill(part, part + hn::Lanes(d), 0.f);
      std::copy(src, src + n, part);
      src = part;
    }
    const auto limit = hn::PromoteTo(d, hn::LoadU(df, src));
    zOut = hn::IfThenElse(hn::Lt(limit, zOut), limit, zOut);
  }
  // As the reference: pieces of a few float ulps of depth (a ray through a shared edge or
  // vertex) are left out.
  const auto sliver = hn::Mul(
    hn::Set(d, 4.0 * std::numeric_limits<float>::epsilon()), hn::Max(hn::Abs(zIn), hn::Abs(zOut)));
  meets = hn::And(meets, hn::Gt(hn::Sub(zOut, zIn), sliver));
  const uint64_t m = MaskBits(d, meets);
  if (!m)
  {
    return;
  }
  hn::Vec<D> s0, slope;
  ExactScalar(d, t, c.Ortho, b, a, zIn, s0, slope);
  // The sample slab of the entry, clamped to the frame's.
  const auto k = hn::Floor(hn::Div(hn::Sub(zIn, zBegin), hn::Set(d, ds.Step)));
  hn::Store(hn::Min(hn::Max(k, zero), hn::Set(d, static_cast<double>(ds.Count - 1))), d, s.KpLo);
  hn::Store(zIn, d, s.PLo);
  hn::Store(zOut, d, s.PHi);
  hn::Store(s0, d, s.S0);
  hn::Store(slope, d, s.Slope);
  EmitExact(m, pixel0, s, out);
}

void RasterizeCellExactSIMD(const View& view,
  const DepthSampling& ds,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  const float* lastDepth,
  std::vector<ExactSegment>& out)
{
  const hn::ScalableTag<double> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  ExactCell c;
  c.Ortho = view.Parallel();
  for (int f = 0; f < 4; ++f)
  {
    c.Face[f] =
      c.Ortho ? detail::ParallelBound(t.N[f], t.D[f]) : detail::PerspectiveBound(t.N[f], t.D[f]);
  }
  c.ZBegin = ds.Begin;
  c.ZEnd = ds.Begin + ds.Step * ds.Count;
  c.Radius = detail::CellRadius(t);
  LaneStore s;
  for (int py = cell.Y0; py <= cell.Y1; ++py)
  {
    const double b = tile.RayB[py];
    double rowB[4];
    for (int f = 0; f < 4; ++f)
    {
      rowB[f] = c.Face[f].Cb * b;
    }
    const int rowStart = (py - tile.Y0) * tile.W - tile.X0; // + px: the tile pixel
    for (int x0 = cell.X0; x0 <= cell.X1; x0 += lanes)
    {
      RasterizeExactLanes(d, ds, t, cell, tile, c, lastDepth, rowB, b, x0, rowStart + x0, s, out);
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

HWY_EXPORT(RasterizeCellExactSIMD);

void RasterizeCellExact(const View& view,
  const DepthSampling& depth,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  const float* lastDepth,
  std::vector<ExactSegment>& out)
{
  HWY_DYNAMIC_DISPATCH(RasterizeCellExactSIMD)(view, depth, t, cell, tile, lastDepth, out);
}
} // namespace hvr
#endif
