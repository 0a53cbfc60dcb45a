// Interactive frames: how coarse an image to render while the user moves the camera, so that
// a frame takes about a target time, and how a reduced image maps onto the full one.
//
// A frame at image sample distance d (VTK's ImageSampleDistance: one ray per d x d pixels)
// renders an image of ceil(W / d) x ceil(H / d) pixels of the same frustum (the same camera
// matrices: window centre, tiles and off-axis projections included), which is drawn stretched
// over the W x H viewport. Its time is modelled as
//   t(d) = F + P (d0 / d)^2
// where F is the part that depends on the cells only (setting up, assessing and classifying
// them, gathering statistics) and P the part of a frame at distance d0 that scales with the
// number of rays (sampling, exchanges, compositing, collecting, drawing), both measured on
// the last frame.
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
};

/// The cost of a frame from its statistics (the mapper's JSON: "total_seconds" and
/// "phases"); the phases setup, assess, classify and statistics are the fixed part, every
/// other phase scales with the rays. Invalid without a positive total.
FrameCost FrameCostFromStatistics(const nlohmann::ordered_json& frame, double imageSampleDistance);

struct InteractiveTarget
{
  double Seconds = 0.2;       ///< the time a frame should take
  double MinimumDistance = 1; ///< the finest image sample distance allowed
  double MaximumDistance = 8; ///< the coarsest
};

/// The image sample distance in [MinimumDistance, MaximumDistance] at which the model of
/// `last` takes target.Seconds: d0 sqrt(P / (Seconds - F)). The coarsest when `last` is
/// invalid or its fixed part alone takes the whole target; the finest when its rays cost
/// nothing. The same inputs give the same bits (ranks that agree on the inputs agree on it).
double ChooseImageSampleDistance(const FrameCost& last, const InteractiveTarget& target);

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
