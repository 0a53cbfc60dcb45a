#include "HvrFrameQuality.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"

#include <algorithm>

namespace
{
HvrFrameQuality LocalQuality(const HvrQualitySettings& s, double rate, const hvr::FrameCost& last)
{
  HvrFrameQuality q;
  const double still = std::max(1.0, s.ImageSampleDistance);
  q.Interactive = rate >= s.InteractiveUpdateRate;
  q.ImageSampleDistance = still;
  q.SamplesPerRay = s.SamplesPerRay;
  if (!q.Interactive)
  {
    return q;
  }
  // Automatic samples (0) are for still frames (their pilots cost more than an interactive
  // frame may): interactive ones start from InteractiveSamplesPerRay.
  const int stillSamples = s.SamplesPerRay > 0 ? s.SamplesPerRay : s.InteractiveSamplesPerRay;
  q.SamplesPerRay = std::max(1, std::min(s.InteractiveSamplesPerRay, stillSamples));
  if (s.AutoAdjustSampleDistances)
  {
    hvr::InteractiveTarget target;
    target.Seconds =
      s.InteractiveFrameTime > 0 ? s.InteractiveFrameTime : (rate > 0 ? 1.0 / rate : 1.0);
    target.MinimumDistance = std::max(still, s.MinimumImageSampleDistance);
    target.MaximumDistance = s.MaximumImageSampleDistance;
    target.StillSamplesPerRay = stillSamples;
    target.MaximumSamplesPerRay = q.SamplesPerRay;
    const hvr::InteractiveQuality chosen = hvr::ChooseInteractiveQuality(last, target);
    q.ImageSampleDistance = chosen.ImageSampleDistance;
    q.SamplesPerRay = chosen.SamplesPerRay;
  }
  return q;
}
}

HvrFrameQuality HvrChooseFrameQuality(const HvrQualitySettings& settings,
  double desiredUpdateRate,
  const hvr::FrameCost& last,
  vtkMultiProcessController* parallel)
{
  HvrFrameQuality q = LocalQuality(settings, desiredUpdateRate, last);
  if (parallel && parallel->GetNumberOfProcesses() > 1)
  {
    // Minima of (not interactive, -distance, samples): interactive on every rank if it is on
    // one, the coarsest image, the fewest samples.
    double mine[3] = {
      q.Interactive ? 0.0 : 1.0, -q.ImageSampleDistance, static_cast<double>(q.SamplesPerRay)
    };
    double all[3];
    parallel->AllReduce(mine, all, 3, vtkCommunicator::MIN_OP);
    q.Interactive = all[0] == 0.0;
    q.ImageSampleDistance = -all[1];
    q.SamplesPerRay = static_cast<int>(all[2]);
  }
  return q;
}
