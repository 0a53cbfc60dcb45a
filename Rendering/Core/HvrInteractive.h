// Interactive frames: how coarse an image, and how few samples per ray, to render while the
// user moves the camera, so that a frame takes about a target time, and how a reduced image
// maps onto the full one.
//
// A frame at image sample distance d (VTK's ImageSampleDistance: one ray per d x d pixels)
// renders an image of ceil(W / d) x ceil(H / d) pixels of the same frustum (the same camera
// matrices: window centre, tiles and off-axis projections included), which is drawn stretched
// over the W x H viewport, with s(d) samples per ray: the still frame's S / d (the same
// spacing along the rays as across them, relative to the still frame), at most the
// interactive maximum and at least the minimum. Its time is modelled as
//   t(d) = F + P (d0 / d)^2 s(d) / s0
// where F is the part that depends on the cells only (setting up, assessing and classifying
// them, gathering statistics) and P the part of the last frame (at distance d0, s0 samples
// per ray) that scales with rays x samples (sampling, exchanges, compositing, collecting,
// drawing). Measured on the 1M-cell Enzo-like mesh, zoom-in, 1024 x 768, 2 threads: the
// sampling step's segments and samples follow rays x samples (about 1 sample per segment:
// the cells are thinner than the sample spacing), and so does its time (1/8 resolution: 128
// samples per ray 0.17-0.19 s, 32 samples 0.09-0.16 s; on a loaded machine); the assessment
// (F) took 0.03-0.10 s whatever the resolution.
#ifndef HvrInteractive_h
#define HvrInteractive_h

#include <nlohmann/json.hpp>

#include <vector>

namespace hvr
{

/// What the last frame cost, split by the model above.
struct FrameCost
{
  bool Valid = false;
  double Seconds = 0;             ///< the whole frame
  double PixelSeconds = 0;        ///< the part that scales with the rays (P)
  double ImageSampleDistance = 1; ///< d0, the distance it was rendered at
  int SamplesPerRay = 1;          ///< s0, its samples per ray
  bool Interactive = false;       ///< whether it was an interactive frame
};

/// The cost of a frame from its statistics (the mapper's JSON: "total_seconds", "phases",
/// "samples_per_ray"); the phases setup, assess, classify and statistics are the fixed part,
/// every other phase scales with rays x samples. Invalid without a positive total.
FrameCost FrameCostFromStatistics(const nlohmann::ordered_json& frame, double imageSampleDistance);

struct InteractiveTarget
{
  double Seconds = 0.2;            ///< the time a frame should take
  double MinimumDistance = 1;      ///< the finest image sample distance allowed
  double MaximumDistance = 8;      ///< the coarsest
  int StillSamplesPerRay = 512;    ///< S
  int MaximumSamplesPerRay = 128;  ///< the interactive samples per ray at most
  int MinimumSamplesPerRay = 16;   ///< and at least (unless the maximum is lower)
  double MaximumRefinement = 1.25; ///< the most a distance shrinks from one frame to the next
};

/// s(d): ceil(S / d) within [min(Minimum, Maximum), Maximum] samples per ray.
int InteractiveSamplesPerRay(const InteractiveTarget& target, double distance);

struct InteractiveQuality
{
  double ImageSampleDistance = 1;
  int SamplesPerRay = 1;
};

/// The finest image sample distance d in [MinimumDistance, MaximumDistance] at which the
/// model of `last` takes at most target.Seconds, and s(d). The finest when the model takes
/// less already there; the coarsest when `last` is invalid, when the model takes longer
/// even there (its fixed part alone may exceed the target), and when `last` is a still frame
/// (the first interactive frame of an interaction): a still frame's cost says little about a
/// much coarser one (measured from a still frame of the 1M-cell mesh, the model's choice took
/// 0.72-0.84 s instead of 0.2: the sampling step has a part per cell that fewer rays do not
/// shrink). After an interactive frame the distance gets finer by at most MaximumRefinement
/// a frame (the model extrapolates less) and coarser at once. The same inputs give the same
/// bits (ranks that agree on the inputs agree on it).
InteractiveQuality ChooseInteractiveQuality(const FrameCost& last, const InteractiveTarget& target);

/// Edge of the reduced image: ceil(size / distance), at least 1 (distance >= 1).
int ReducedImageSize(int size, double distance);

/// Point-samples a full image (fullW x fullH values, row-major, row 0 at the bottom) at the
/// pixel centres of a reduced image of the same extent (w x h): each reduced pixel takes the
/// full pixel that contains its centre. E.g. the z-buffer's depths for the rays of a reduced
/// image. `full` must hold fullW * fullH values.
void PointSampleImage(const std::vector<float>& full,
  int fullW,
  int fullH,
  int w,
  int h,
  std::vector<float>& reduced);

} // namespace hvr

#endif
