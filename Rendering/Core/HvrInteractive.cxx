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
  return cost;
}

double ChooseImageSampleDistance(const FrameCost& last, const InteractiveTarget& target)
{
  const double lo = std::max(1.0, target.MinimumDistance);
  const double hi = std::max(lo, target.MaximumDistance);
  if (!last.Valid)
  {
    return hi;
  }
  const double fixed = last.Seconds - last.PixelSeconds;
  const double budget = target.Seconds - fixed; // what the rays may take
  if (!(budget > 0))
  {
    return hi;
  }
  const double d = last.ImageSampleDistance * std::sqrt(last.PixelSeconds / budget);
  return std::isfinite(d) ? std::min(hi, std::max(lo, d)) : hi;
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
