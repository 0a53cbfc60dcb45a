#include "HvrRasterize.h"

#include "HvrRasterizeDetail.h"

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

} // namespace hvr
