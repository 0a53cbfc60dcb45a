// The exact integration of a ray (integration mode Exact): every piece of the ray through a
// cell is integrated in closed form instead of being sampled.
//
// Along a segment (a ray's stretch through one tetrahedron, HvrRasterize.h) the scalar is
// linear in depth. The transfer function is piecewise linear in the scalar (its model,
// TransferFunction::SetModel: VTK's own nodes when its functions are piecewise linear in RGB,
// else the table's entries), so the segment is cut where its scalar crosses a breakpoint,
// and on each piece the attenuation tau and the colour c are linear along the ray: the piece
// is integrated exactly (HvrExactIntegral.h) and composited front to back. The cost is per
// segment and per breakpoint crossed, not per sample: the same at any samples per ray.
//
// Segments with zero attenuation all along are dropped as they are rasterized (RasterizeBin,
// HvrSampler.cxx; IntegrateRay skips any that remain): a ray's partial ends before such a
// stretch and another opens after it.
//
// Partials are as in sampled mode, with continuous depth intervals; segments that meet
// (within float rounding of their depths) continue one partial. A segment split anywhere (by
// a tile, a rank, a depth chunk) integrates to the same value: the closed form composites
// exactly (tested: ExactIntegral suite, additivity).
#ifndef HvrExactKernel_h
#define HvrExactKernel_h

#include "HvrRasterize.h"
#include "HvrSampleKernel.h"
#include "HvrTransferFunction.h"

#include <cstdint>
#include <vector>

namespace hvr
{
/// Integrates segments [0, n) of one ray (sorted by ZIn, disjoint) behind what the ray holds
/// (RayState::Length is the world length per unit of view depth); partials closed on the way
/// are appended to `closed`. The ray stops at the end of the piece at which its opacity
/// reaches `stop`. Returns the number of pieces integrated.
int64_t IntegrateRay(const TransferFunction& tf,
  const ExactSegment* segments,
  int32_t n,
  float stop,
  RayState& ray,
  std::vector<Partial>& closed);
} // namespace hvr

#endif
