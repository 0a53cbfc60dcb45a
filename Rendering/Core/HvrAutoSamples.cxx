#include "HvrAutoSamples.h"

#include <algorithm>
#include <cmath>

namespace hvr
{
std::vector<uint8_t> PilotBlocks(int nx, int ny, int stride)
{
  nx = std::max(nx, 0);
  ny = std::max(ny, 0);
  std::vector<uint8_t> blocks(static_cast<size_t>(nx) * ny, 1);
  // The coarsest lattice up to `stride` that still holds 16 pilot blocks.
  stride = std::max(stride, 1);
  while (stride > 1 && (nx / stride) * (ny / stride) < 16)
  {
    --stride;
  }
  if (stride == 1)
  {
    return blocks;
  }
  const int off = stride / 2;
  for (int by = 0; by < ny; ++by)
  {
    for (int bx = 0; bx < nx; ++bx)
    {
      blocks[static_cast<size_t>(by) * nx + bx] = (bx % stride == off && by % stride == off);
    }
  }
  return blocks;
}

namespace
{
/// The quantile q of the largest channel errors of `a` against `ref` over the pixels covered
/// in any of the three images; -1 if none is.
double ErrorQuantile(const std::vector<float>& ref,
  const std::vector<float>& a,
  const std::vector<float>& b,
  double q)
{
  std::vector<double> e;
  for (size_t p = 0; p + 3 < ref.size(); p += 4)
  {
    if (ref[p + 3] > 0 || a[p + 3] > 0 || b[p + 3] > 0)
    {
      double worst = 0;
      for (int c = 0; c < 4; ++c)
      {
        worst = std::max(worst, std::fabs(static_cast<double>(a[p + c]) - ref[p + c]));
      }
      e.push_back(worst);
    }
  }
  if (e.empty())
  {
    return -1;
  }
  const size_t k = std::min(e.size() - 1,
    static_cast<size_t>(std::max(0.0, std::ceil(q * static_cast<double>(e.size())) - 1)));
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(k), e.end());
  return e[k];
}
} // namespace

SampleChoice ChooseFromPilots(const std::vector<float>& exact,
  const std::vector<float>& sampled0,
  const std::vector<float>& sampled1,
  const AutoSamplesOptions& options)
{
  SampleChoice c;
  const int smin = std::max(1, options.MinSamples);
  const int smax = std::max(smin, options.MaxSamples);
  c.Samples = smin;
  if (exact.size() != sampled0.size() || exact.size() != sampled1.size())
  {
    c.Bound = "no visible cells";
    return c;
  }
  const double q = std::min(std::max(options.Quantile, 0.0), 1.0);
  const double e0 = ErrorQuantile(exact, sampled0, sampled1, q);
  const double e1 = ErrorQuantile(exact, sampled1, sampled0, q);
  if (e0 < 0)
  {
    c.Bound = "no visible cells";
    return c;
  }
  const double s0 = std::max(1, options.PilotSamples[0]);
  const double s1 = std::max(s0 + 1, static_cast<double>(options.PilotSamples[1]));
  c.PilotErrors[0] = e0;
  c.PilotErrors[1] = e1;
  // The order of the fit: measured between the pilots, within [1, 2] (the midpoint rule's
  // orders with and without jumps; outside it, the pilots are not yet converging or meet
  // the 8-bit floor of their own float rounding).
  double p = 1;
  if (e1 > 0 && e0 > e1)
  {
    p = std::log(e0 / e1) / std::log(s1 / s0);
  }
  p = std::min(std::max(p, 1.0), 2.0);
  c.Order = p;
  // Aim below the target: the pilots see a sample of the pixels.
  const double target = std::max(options.TargetError * options.Margin, 1e-12);
  double s = e1 > 0 ? s1 * std::pow(e1 / target, 1.0 / p)
                    : s0 * std::pow(std::max(e0, 0.0) / target, 1.0 / p);
  s = std::ceil(std::min(std::max(s, 1.0), 1e9));
  c.Samples = static_cast<int>(std::min<double>(std::max<double>(s, smin), smax));
  c.EstimatedError = (e1 > 0 ? e1 * std::pow(s1 / c.Samples, p) : e0 * std::pow(s0 / c.Samples, p));
  c.Bound = c.Samples == smin && s <= smin
    ? "minimum"
    : (c.Samples == smax && s > smax ? "maximum" : "target error");
  return c;
}
} // namespace hvr
