// Final compositing (paper section 3.5.2): order each pixel's partial composites by their
// first sample and combine them front to back (eq. 3).
#ifndef HvrCompositor_h
#define HvrCompositor_h

#include "HvrParallel.h"
#include "HvrPartial.h"
#include "HvrSampler.h"

#include <vector>

namespace hvr
{
struct CompositeStats
{
  int64_t Partials = 0;
  int64_t Overlaps = 0; ///< partials whose run overlapped a previous one (inconsistent input)
};

/// Composites the partials of pixels [0, W*H) of `in` into premultiplied RGBA floats
/// (4 per pixel, row 0 at the bottom). Partials within a pixel may come in any order; they
/// are sorted in place.
void CompositePartials(PartialImage& in,
  const ParallelFor& pfor,
  std::vector<float>& rgba,
  CompositeStats& stats);

/// Sorts a pixel's partials by ZStart and composites them into acc (front to back, in double).
/// Returns the number of partials that overlap one in front of them by more than
/// PartialDepthTolerance.
int64_t CompositePixel(Partial* begin, Partial* end, float acc[4]);
} // namespace hvr

#endif
