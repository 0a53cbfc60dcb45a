// Partial composites (paper section 3.2) and their front-to-back algebra (eq. 1-3).
//
// A partial composite is a run of consecutive samples k = First .. Last of one ray,
// composited front to back into a premultiplied colour (R, G, B) and an opacity A:
//   C = sum_i c_i a_i prod_{j<i} (1 - a_j),   A = 1 - prod_i (1 - a_i)         (eq. 2)
// Runs of one ray never overlap (each sample belongs to exactly one cell), so partials from
// any number of cells and ranks are ordered by First and combined with
//   C = sum_p C_p prod_{q<p} (1 - A_q)                                          (eq. 3)
#ifndef HvrPartial_h
#define HvrPartial_h

#include <cstdint>

namespace hvr
{

struct Partial
{
  float R = 0, G = 0, B = 0, A = 0; ///< premultiplied colour and opacity
  int32_t First = 0, Last = -1;     ///< first and last sample index of the run
};
static_assert(sizeof(Partial) == 24, "a partial composite is 24 bytes");

/// acc (in front) <- acc over p (behind): eq. 3 one step at a time.
inline void CompositeBehind(float acc[4], const Partial& p)
{
  const float t = 1.f - acc[3];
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

/// The partial of the concatenated runs front then back (front.Last < back.First).
inline Partial Concatenate(const Partial& front, const Partial& back)
{
  Partial r;
  const float t = 1.f - front.A;
  r.R = front.R + t * back.R;
  r.G = front.G + t * back.G;
  r.B = front.B + t * back.B;
  r.A = front.A + t * back.A;
  r.First = front.First;
  r.Last = back.Last;
  return r;
}

} // namespace hvr

#endif
