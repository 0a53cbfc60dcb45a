// Sampling the ray segments of one pixel through the transfer function and compositing them
// front to back into partial composites (eq. 2): the innermost loop of the renderer.
//
// Sample k of a segment has the scalar s_k = Value + Slope * (k - First) (float arithmetic,
// the same on every rank), the table colour c and attenuation tau at s_k, and the opacity
// alpha_k = 1 - exp(-tau L) for the world length L one sample stands for. A partial goes on
// over segments that are contiguous (the next starts one sample after the last one ended)
// and is closed at a gap. The ray stops after the sample at which its opacity (the closed
// partials in front, then the open one) reaches `stop`.
//
// SampleRayReference is the plain loop (the arithmetic of AddSample in HvrPartial.h, with
// alpha = -expm1(-tau L), exact however faint the sample). SampleRay computes the samples'
// colours and opacities with SIMD (Google Highway, dispatched at run time to the best
// instruction set of the CPU): within a vector of samples the opacity of samples 0 .. l by
// themselves, E_l = -expm1(prefix sum of -tau L), and each sample's weight the opacity it
// adds, (1 - A) (E_l - E_l-1); it differs from the reference by the rounding of expm1 and of
// those differences (tested: TestSampleKernel). Both accumulate the open partial in double:
// a float opacity of 1/2 cannot take a weight below 3e-8, and a float transmittance near 1
// none below 6e-8 (10^5 samples of tau L = 1e-9 made opacity 0).
#ifndef HvrSampleKernel_h
#define HvrSampleKernel_h

#include "HvrPartial.h"
#include "HvrRasterize.h"
#include "HvrTransferFunction.h"

#include <cstdint>
#include <vector>

namespace hvr
{
/// One ray's compositing state between calls.
struct RayState
{
  /// The open partial, if HasOpen: premultiplied colour and opacity in double (see above),
  /// and its transmittance T = 1 - A, which exact mode keeps apart (1 - A loses T's low
  /// digits once T < 1/2, T loses A's once A < 1/2).
  double R = 0, G = 0, B = 0, A = 0, T = 1;
  int32_t First = 0, Last = -1; ///< its samples
  double Front = 0;             ///< opacity of the ray's closed partials
  float Length = 0;             ///< world length per sample
  int32_t Samples = 1; ///< samples per ray: a closed partial covers [First / S, (Last + 1) / S]
  /// Exact mode: the open partial's view depths, and how view depth becomes normalized
  /// depth ((z - DepthBegin) DepthScale).
  bool Exact = false;
  float ZFirst = 0, ZLast = 0;
  double DepthBegin = 0, DepthScale = 1;
  bool HasOpen = false;
  bool Done = false; ///< opaque: takes no more samples
};

/// Composites segments [0, n) of one ray (sorted by First, disjoint) behind what the ray
/// holds; partials closed on the way (with any opacity) are appended to `closed`. Returns the
/// number of samples taken.
int64_t SampleRayReference(const TransferFunction& tf,
  const Segment* segments,
  int32_t n,
  float stop,
  RayState& ray,
  std::vector<Partial>& closed);

/// The same, faster.
int64_t SampleRay(const TransferFunction& tf,
  const Segment* segments,
  int32_t n,
  float stop,
  RayState& ray,
  std::vector<Partial>& closed);

/// Closes the ray's open partial: appended to `closed` (with its depth interval) if it has
/// any opacity, and then part of the ray's opacity in front.
void CloseRay(RayState& ray, std::vector<Partial>& closed);

/// The instruction set SampleRay runs on (e.g. "AVX3", "AVX2", "SSE4").
const char* SampleKernelTarget();
} // namespace hvr

#endif
