#include "HvrCostModel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hvr
{
namespace cost
{
int64_t EstimatedSamples(const VisibleCell& c, const DepthSampling& depth)
{
  const int64_t k0 = depth.FirstAtOrAfter(c.ZMin);
  const int64_t k1 = depth.LastAtOrBefore(c.ZMax);
  if (k1 < k0)
  {
    return 0;
  }
  return static_cast<int64_t>(c.X1 - c.X0 + 1) * (c.Y1 - c.Y0 + 1) * (k1 - k0 + 1);
}

int ThresholdBin(double est)
{
  if (!(est >= 1))
  {
    return 0;
  }
  return std::min(ThresholdBins - 1, static_cast<int>(std::floor(std::log2(est))));
}

ThresholdHistogram EmptyHistogram()
{
  return ThresholdHistogram(2 * ThresholdBins, 0.0);
}

void AddToHistogram(ThresholdHistogram& h, double est)
{
  const int b = ThresholdBin(est);
  h[2 * b] += est;
  h[2 * b + 1] += 1;
}

double ChooseThreshold(const std::vector<ThresholdHistogram>& hist, int ranks)
{
  // Candidate c in [-1, Bins-1]: cells with ThresholdBin(est) > c are large (threshold
  // 2^(c+1) - 1); c = Bins - 1: none is large.
  const int n = std::max(1, ranks);
  auto predicted = [&](int c)
  {
    double worstSmall = 0, large = 0;
    for (const auto& h : hist)
    {
      double small = 0;
      for (int b = 0; b < ThresholdBins; ++b)
      {
        if (b <= c)
        {
          small += h[2 * b];
        }
        else
        {
          large += h[2 * b] + LargeCellOverhead * h[2 * b + 1];
        }
      }
      worstSmall = std::max(worstSmall, small);
    }
    return worstSmall + large / n;
  };
  const double objectOrder = predicted(ThresholdBins - 1);
  double best = objectOrder;
  int bestC = ThresholdBins - 1;
  for (int c = -1; c < ThresholdBins - 1; ++c)
  {
    const double v = predicted(c);
    if (v < best)
    {
      best = v;
      bestC = c;
    }
  }
  if (bestC == ThresholdBins - 1 || objectOrder <= ObjectOrderPreference * best)
  {
    return std::numeric_limits<double>::infinity();
  }
  return std::ldexp(1.0, bestC + 1) - 1.0;
}

void AddLargeCellCost(const TetSetup& t,
  const VisibleCell& r,
  const View& view,
  const DepthSampling& depth,
  const TileGrid& grid,
  int chunkDepth,
  std::vector<double>& cost)
{
  if (depth.Count <= 0)
  {
    return;
  }
  const bool ortho = view.Parallel();
  const int stride = CoarseRayStride;
  const double zlo = depth.Begin, zhi = depth.Begin + depth.Step * depth.Count;
  // The rasterizer visits every pixel of the bounding box once per depth chunk the cell
  // spans (the face tests), whether the ray hits the cell or not.
  const int64_t k0 = depth.FirstAtOrAfter(r.ZMin), k1 = depth.LastAtOrBefore(r.ZMax);
  const int64_t K = std::max(1, chunkDepth);
  const double chunks = k1 >= k0 ? static_cast<double>(k1 / K - k0 / K + 1) : 0.0;
  // One ray at the centre of each stride x stride cell of the bounding box, standing for the
  // pixels of that cell.
  for (int cy0 = r.Y0; cy0 <= r.Y1; cy0 += stride)
  {
    const int cy1 = std::min<int>(cy0 + stride - 1, r.Y1);
    const int y = (cy0 + cy1) / 2;
    const double b = view.RayB(y);
    for (int cx0 = r.X0; cx0 <= r.X1; cx0 += stride)
    {
      const int cx1 = std::min<int>(cx0 + stride - 1, r.X1);
      const int x = (cx0 + cx1) / 2;
      const double a = view.RayA(x);
      const double pixels = static_cast<double>(cx1 - cx0 + 1) * (cy1 - cy0 + 1);
      double z0 = zlo, z1 = zhi;
      for (int f = 0; f < 4 && z0 < z1; ++f)
      {
        const double* n = t.N[f];
        const double h0 = ortho ? n[0] * a + n[1] * b - t.D[f] : -t.D[f];
        const double h1 = ortho ? n[2] : n[0] * a + n[1] * b + n[2];
        if (h1 > 0)
        {
          z0 = std::max(z0, -h0 / h1);
        }
        else if (h1 < 0)
        {
          z1 = std::min(z1, -h0 / h1);
        }
        else if (h0 < 0)
        {
          z1 = z0;
        }
      }
      double& slot = cost[grid.BlockOf(x, y)];
      slot += PixelTestCost * chunks * pixels;
      if (z1 > z0)
      {
        slot += (z1 - z0) / depth.Step * pixels;
      }
    }
  }
}

void AddSmallCellCost(const VisibleCell& c, const TileGrid& grid, std::vector<double>& cost)
{
  const int B = grid.Block;
  for (int by = c.Y0 / B; by <= c.Y1 / B; ++by)
  {
    for (int bx = c.X0 / B; bx <= c.X1 / B; ++bx)
    {
      const Rect r = grid.BlockRect(by * grid.NX + bx);
      const double overlap =
        static_cast<double>(std::min<int>(r.X1 - 1, c.X1) - std::max<int>(r.X0, c.X0) + 1) *
        (std::min<int>(r.Y1 - 1, c.Y1) - std::max<int>(r.Y0, c.Y0) + 1);
      cost[by * grid.NX + bx] += SmallCellPartialCost * overlap;
    }
  }
}
} // namespace cost
} // namespace hvr
