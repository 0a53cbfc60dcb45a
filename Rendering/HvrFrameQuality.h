// The quality of one frame (VTK glue): still or interactive, the image sample distance and
// the samples per ray, from the mapper's settings, the render window's desired update rate
// (VTK's still / interactive convention) and the last frame's cost; the same on every rank.
#ifndef HvrFrameQuality_h
#define HvrFrameQuality_h

#include "HvrInteractive.h"

class vtkMultiProcessController;

/// The mapper's settings that decide a frame's quality (see vtkHybridUnstructuredVolumeMapper).
struct HvrQualitySettings
{
  int SamplesPerRay = 512;
  double ImageSampleDistance = 1;
  bool AutoAdjustSampleDistances = true;
  double MinimumImageSampleDistance = 1;
  double MaximumImageSampleDistance = 8;
  double InteractiveUpdateRate = 1;
  int InteractiveSamplesPerRay = 128;
  double InteractiveFrameTime = 0;
};

struct HvrFrameQuality
{
  bool Interactive = false;
  double ImageSampleDistance = 1;
  int SamplesPerRay = 512;
};

/// A render is interactive when the window's desired update rate is at least
/// InteractiveUpdateRate (vtkSmartVolumeMapper's rule: VTK's interactor asks 15 frames a
/// second while the user interacts and 0.0001 after; ParaView's interactive renders 5, its
/// still renders 0.002). An interactive render takes min(InteractiveSamplesPerRay,
/// SamplesPerRay) samples per ray and, with AutoAdjustSampleDistances, the image sample
/// distance in [max(Minimum, ImageSampleDistance), Maximum] at which the last frame's cost
/// model takes InteractiveFrameTime (if positive, else 1 / rate) seconds; a still render
/// takes SamplesPerRay and ImageSampleDistance. With a controller of several processes the
/// ranks agree (collective: one all-reduce; interactive if any rank is, the coarsest
/// distance, the fewest samples), so that they render the same image size and samples.
HvrFrameQuality HvrChooseFrameQuality(const HvrQualitySettings& settings,
  double desiredUpdateRate,
  const hvr::FrameCost& last,
  vtkMultiProcessController* parallel);

#endif
