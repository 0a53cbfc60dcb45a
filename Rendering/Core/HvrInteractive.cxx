#include "HvrInteractive.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace hvr
{

FrameCost FrameCostFromStatistics(const nlohmann::ordered_json& frame, double imageSampleDistance)
{
  FrameCost cost;
  const double total = frame.value("total_seconds", 0.0);
  if (!(total > 0) || !std::isfinite(total) || !frame.contains("phases"))
  {
    return cost;
  }
  double fixed = 0;
  for (const auto& phase : frame["phases"].items())
  {
    const std::string& name = phase.key();
    if (name == "setup" || name == "assess" || name == "classify" || name == "statistics")
    {
      fixed += std::max(0.0, phase.value().get<double>());
    }
  }
  cost.Valid = true;
  cost.Seconds = total;
  cost.PixelSeconds = std::max(0.0, total - fixed);
  cost.ImageSampleDistance = std::max(1.0, imageSampleDistance);
  cost.SamplesPerRay = std::max(1, frame.value("samples_per_ray", 1));
  return cost;
}

int InteractiveSamplesPerRay(const InteractiveTarget& target, double distance)
{
  const int hi = std::max(1, target.MaximumSamplesPerRay);
  const int lo = std::max(1, std::min(target.MinimumSamplesPerRay, hi));
  const double s = std::ceil(std::max(1, target.StillSamplesPerRay) / std::max(1.0, distance));
  return static_cast<int>(std::min<double>(hi, std::max<double>(lo, s)));
}

InteractiveQuality ChooseInteractiveQuality(const FrameCost& last, const InteractiveTarget& target)
{
  const double lo = std::max(1.0, target.MinimumDistance);
  const double hi = std::max(lo, target.MaximumDistance);
  auto at = [&target](double d) {
    return InteractiveQuality{ d, InteractiveSamplesPerRay(target, d) };
  };
  if (!last.Valid)
  {
    return at(hi);
  }
  // The model's time of the rays at distance d (it does not grow with d), and what the
  // target leaves them.
  auto rays = [&](double d)
  {
    const double r = last.ImageSampleDistance / d;
    return last.PixelSeconds * r * r * InteractiveSamplesPerRay(target, d) /
      std::max(1, last.SamplesPerRay);
  };
  const double budget = target.Seconds - (last.Seconds - last.PixelSeconds);
  if (rays(lo) <= budget)
  {
    return at(lo);
  }
  if (!(rays(hi) <= budget) || !last.Interactive)
  {
    return at(hi);
  }
  double a = lo, b = hi; // rays(a) > budget >= rays(b)
  for (int i = 0; i < 60 && b - a > 1e-9 * b; ++i)
  {
    const double m = 0.5 * (a + b);
    (rays(m) <= budget ? b : a) = m;
  }
  const double slowest = last.ImageSampleDistance / std::max(1.0, target.MaximumRefinement);
  return at(std::min(hi, std::max(b, slowest)));
}

int ReducedImageSize(int size, double distance)
{
  if (size <= 0)
  {
    return size;
  }
  const double d = std::max(1.0, distance);
  return std::max(1, static_cast<int>(std::ceil(size / d)));
}

void PointSampleImage(const std::vector<float>& full,
  int fullW,
  int fullH,
  int w,
  int h,
  std::vector<float>& reduced)
{
  reduced.assign(static_cast<size_t>(std::max(0, w)) * std::max(0, h), 0.f);
  if (fullW <= 0 || fullH <= 0 || full.size() < static_cast<size_t>(fullW) * fullH)
  {
    return;
  }
  for (int y = 0; y < h; ++y)
  {
    // The reduced pixel's centre (y + 0.5) / h of the extent falls in full row floor(...).
    const int fy = std::min(fullH - 1, static_cast<int>((y + 0.5) * fullH / h));
    for (int x = 0; x < w; ++x)
    {
      const int fx = std::min(fullW - 1, static_cast<int>((x + 0.5) * fullW / w));
      reduced[static_cast<size_t>(y) * w + x] = full[static_cast<size_t>(fy) * fullW + fx];
    }
  }
}

} // namespace hvr
