// Partial composites (paper section 3.2) and their front-to-back algebra (eq. 1-3).
//
// A partial composite is a stretch [ZStart, ZEnd] of one ray, composited front to back into
// a premultiplied colour (R, G, B) and an opacity A:
//   sampled: samples k = First .. Last, each standing for the depth slab around it,
//            C = sum_i c_i a_i prod_{j<i} (1 - a_j),   A = 1 - prod_i (1 - a_i)     (eq. 2)
//   exact:   the ray's pieces through cells, each integrated in closed form
//            (HvrExactIntegral.h) and composited the same way.
// Depths are the frame's normalized depth t in [0, 1] (0 where its depth range starts, 1
// where it ends: DepthSampling::Normalized), so a partial of samples First .. Last covers
// [First / S, (Last + 1) / S] and the partials of any mode tile a ray without overlapping.
// Stretches of one ray never overlap (each sample, each piece of the ray, belongs to exactly
// one cell), so partials from any number of cells and ranks are ordered by ZStart and
// combined with
//   C = sum_p C_p prod_{q<p} (1 - A_q)                                              (eq. 3)
// Two partials that meet (one's ZEnd is the next's ZStart) may differ there by rounding in
// exact mode (the faces of neighbouring cells are computed from their own vertices): depths
// closer than PartialDepthTolerance count as the same.
#ifndef HvrPartial_h
#define HvrPartial_h

#include <cstdint>

namespace hvr
{

struct Partial
{
  float R = 0, G = 0, B = 0, A = 0; ///< premultiplied colour and opacity
  float ZStart = 0, ZEnd = 0;       ///< the stretch of the ray, normalized depth
};
static_assert(sizeof(Partial) == 24, "a partial composite is 24 bytes");

/// Normalized depths this close are one depth (4 ulps of float at 1): far below a sample
/// slab (1 / S >= 1e-6 for S <= 10^6) and above the rounding of neighbouring faces.
constexpr float PartialDepthTolerance = 4.f / 16777216.f;

/// acc (in front) <- acc over p (behind): eq. 3 one step at a time (the compositor keeps acc
/// in double: a float opacity of 1/2 cannot take a partial's share below 3e-8).
template<class Real>
inline void CompositeBehind(Real acc[4], const Partial& p)
{
  const Real t = 1 - acc[3];
  acc[0] += t * p.R;
  acc[1] += t * p.G;
  acc[2] += t * p.B;
  acc[3] += t * p.A;
}

/// Adds one sample of colour (r, g, b) and opacity a behind the samples already in p.
inline void AddSample(Partial& p, float r, float g, float b, float a)
{
  const float w = (1.f - p.A) * a;
  p.R += w * r;
  p.G += w * g;
  p.B += w * b;
  p.A += w;
}

/// The partial of the stretch front then back (front.ZEnd <= back.ZStart).
inline Partial Concatenate(const Partial& front, const Partial& back)
{
  Partial r;
  const float t = 1.f - front.A;
  r.R = front.R + t * back.R;
  r.G = front.G + t * back.G;
  r.B = front.B + t * back.B;
  r.A = front.A + t * back.A;
  r.ZStart = front.ZStart;
  r.ZEnd = back.ZEnd;
  return r;
}

} // namespace hvr

#endif
