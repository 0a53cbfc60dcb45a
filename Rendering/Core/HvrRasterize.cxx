#include "HvrRasterize.h"

#include "HvrRasterizeDetail.h"

#include <limits>

namespace hvr
{
namespace
{
// The sample range a pixel's ray may take for this cell.
inline bool SampleRange(const RasterCell& cell,
  const RasterTile& tile,
  uint32_t local,
  int64_t& lo,
  int64_t& hi)
{
  lo = cell.K0;
  hi = std::min<int64_t>(cell.K1, tile.LastSample[local]);
  return lo <= hi;
}
} // namespace

void RasterizeCellReference(const View& view,
  const DepthSampling& ds,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  std::vector<Segment>& out,
  int64_t& exactTests)
{
  constexpr double Inf = detail::Inf;
  const bool ortho = view.Parallel();
  for (int py = cell.Y0; py <= cell.Y1; ++py)
  {
    const double b = view.RayB(py);
    for (int px = cell.X0; px <= cell.X1; ++px)
    {
      const uint32_t local = static_cast<uint32_t>((py - tile.Y0) * tile.W + (px - tile.X0));
      int64_t lo, hi;
      if (!SampleRange(cell, tile, local, lo, hi))
      {
        continue;
      }
      const double a = view.RayA(px);
      detail::RayBounds r;
      bool possible = true;
      for (int f = 0; f < 4 && possible; ++f)
      {
        // The plane function along the ray: h0 + h1 z.
        const double* n = t.N[f];
        const double h0 = ortho ? n[0] * a + n[1] * b - t.D[f] : -t.D[f];
        const double h1 = ortho ? n[2] : n[0] * a + n[1] * b + n[2];
        const double delta = t.Delta[f];
        if (h1 > 0)
        {
          const double inv = 1.0 / h1;
          r.PLo = std::max(r.PLo, (-delta - h0) * inv);
          r.SLo = std::max(r.SLo, (delta - h0) * inv);
        }
        else if (h1 < 0)
        {
          const double inv = 1.0 / h1;
          r.PHi = std::min(r.PHi, (-delta - h0) * inv);
          r.SHi = std::min(r.SHi, (delta - h0) * inv);
        }
        else if (h0 < -delta)
        {
          possible = false;
        }
        else if (h0 <= delta)
        {
          r.SLo = Inf; // the ray grazes this face's plane: nothing is sure
        }
      }
      if (possible)
      {
        detail::EmitPixel(view, ds, t, px, py, r, lo, hi, local, out, exactTests);
      }
    }
  }
}

void RasterizeCellExactReference(const View& view,
  const DepthSampling& ds,
  const TetSetup& t,
  const RasterCell& cell,
  const RasterTile& tile,
  const float* lastDepth,
  std::vector<ExactSegment>& out)
{
  const bool ortho = view.Parallel();
  detail::AffineBound face[4];
  for (int f = 0; f < 4; ++f)
  {
    face[f] =
      ortho ? detail::ParallelBound(t.N[f], t.D[f]) : detail::PerspectiveBound(t.N[f], t.D[f]);
  }
  const double zBegin = ds.Begin, zEnd = ds.Begin + ds.Step * ds.Count;
  const double r = detail::CellRadius(t);
  for (int py = cell.Y0; py <= cell.Y1; ++py)
  {
    const double b = tile.RayB[py];
    for (int px = cell.X0; px <= cell.X1; ++px)
    {
      const uint32_t local = static_cast<uint32_t>((py - tile.Y0) * tile.W + (px - tile.X0));
      if (tile.LastSample[local] < 0)
      {
        continue; // the ray is done
      }
      const double a = tile.RayA[px];
      // Bounds on u = 1/z (perspective) or z (parallel) from the four faces.
      double lo = ortho ? -detail::Inf : 0.0, hi = detail::Inf;
      bool meets = true;
      for (int f = 0; f < 4 && meets; ++f)
      {
        const double v = face[f].Ca * a + face[f].Cb * b + face[f].C1;
        if (face[f].Kind > 0)
        {
          hi = std::min(hi, v);
        }
        else if (face[f].Kind < 0)
        {
          lo = std::max(lo, v);
        }
        else
        {
          meets = detail::GrazesFace(t, f, r, ortho, a, b, v)
            ? detail::RayInsideFaceExactly(t, f, ortho, a, b)
            : v > 0;
        }
      }
      if (!meets || !(lo < hi))
      {
        continue;
      }
      double zIn = ortho ? lo : 1.0 / hi;
      double zOut = ortho ? hi : (lo > 0 ? 1.0 / lo : detail::Inf);
      zIn = std::max(zIn, zBegin);
      zOut = std::min(zOut, zEnd);
      if (lastDepth)
      {
        zOut = std::min<double>(zOut, lastDepth[local]);
      }
      // A piece of a few float ulps of depth is a ray through an edge or a vertex that the
      // cell shares (length 0 in exact arithmetic, here rounding): left out, it costs less
      // than the float depths' rounding, and kept, it would lie inside the pieces of the
      // cells around the edge (an "overlapping" partial when they are on another rank).
      const double sliver =
        4.0 * std::numeric_limits<float>::epsilon() * std::max(std::fabs(zIn), std::fabs(zOut));
      if (!(zOut - zIn > sliver))
      {
        continue;
      }
      double s0, slope;
      if (t.Constant)
      {
        s0 = t.Value;
        slope = 0;
      }
      else if (ortho)
      {
        s0 = t.SC + t.G[0] * a + t.G[1] * b + t.G[2] * zIn;
        slope = t.G[2];
      }
      else
      {
        const double g = t.G[0] * a + t.G[1] * b + t.G[2];
        s0 = t.SC + g * zIn;
        slope = g;
      }
      const int64_t k = static_cast<int64_t>(std::floor((zIn - zBegin) / ds.Step));
      ExactSegment& e = out.emplace_back();
      e.Pixel = local;
      e.First = static_cast<int32_t>(std::min<int64_t>(std::max<int64_t>(k, 0), ds.Count - 1));
      e.ZIn = static_cast<float>(zIn);
      e.ZOut = static_cast<float>(zOut);
      e.Value = static_cast<float>(s0);
      e.Slope = static_cast<float>(slope);
    }
  }
}
} // namespace hvr
