#include "HvrExactKernel.h"

#include "HvrExactIntegral.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hvr
{
namespace
{
// Opens a partial at zIn unless the ray's open partial ends there (to within float rounding
// of the two cells' computations of their shared face).
void ContinueOrOpen(RayState& ray, float zIn, std::vector<Partial>& closed)
{
  const float tolerance = 4.f * std::numeric_limits<float>::epsilon() * std::fabs(ray.ZLast);
  if (!(ray.HasOpen && std::fabs(zIn - ray.ZLast) <= tolerance))
  {
    CloseRay(ray, closed);
    ray.R = ray.G = ray.B = ray.A = 0;
    ray.T = 1;
    ray.ZFirst = zIn;
    ray.HasOpen = true;
  }
}
} // namespace

int64_t IntegrateRay(const TransferFunction& tf,
  const ExactSegment* segs,
  int32_t n,
  float stop,
  RayState& ray,
  std::vector<Partial>& closed)
{
  int64_t pieces = 0;
  double front = -1, stopT = 0; // stopT changes only when a partial closes (a division)
  for (int32_t i = 0; i < n && !ray.Done; ++i)
  {
    const ExactSegment& s = segs[i];
    ContinueOrOpen(ray, s.ZIn, closed);
    // The ray's opacity reaches `stop` when the open partial's transmittance falls to stopT.
    if (ray.Front != front)
    {
      front = ray.Front;
      stopT = stop > 1.f ? -1.0 : (front >= stop ? 2.0 : 1.0 - (stop - front) / (1.0 - front));
    }
    // The open partial's transmittance from the value that holds it better: 1 - A while
    // T >= 1/2 (A keeps a small opacity that T, near 1, rounds away), else T (where 1 - A
    // would lose T's low bits). Both are carried, and the colour, in double from segment to
    // segment (in float, 10^5 pieces of alpha 1e-8 behind an opacity of 1/2 added nothing).
    double T = ray.T >= 0.5 ? 1.0 - ray.A : ray.T;
    double R = ray.R, G = ray.G, B = ray.B, A = ray.A;
    // The pieces between the breakpoints the scalar crosses, in the ray's order.
    const double z0 = s.ZIn, z1 = s.ZOut, s0 = s.Value, ds = s.Slope;
    const double sEnd = s0 + ds * (z1 - z0);
    int k = tf.ModelInterval(s0);
    const int kEnd = tf.ModelInterval(sEnd);
    if (T > stopT && tf.ModelTransparent(std::min(k, kEnd), std::max(k, kEnd)))
    {
      ray.ZLast = s.ZOut; // nothing to integrate (measured: half of the segments at zoom-out)
      continue;
    }
    const int step = kEnd >= k ? 1 : -1;
    double za = z0, sa = s0;
    double va[4];
    tf.ModelValue(k, sa, va);
    while (true)
    {
      // This piece ends at the interval's far breakpoint, or at the segment's end.
      double zb = z1, sb = sEnd;
      if (k != kEnd)
      {
        sb = tf.ModelBreakpoint(step > 0 ? k + 1 : k);
        zb = ds != 0 ? std::min(z1, std::max(za, z0 + (sb - s0) / ds)) : z1;
      }
      double vb[4];
      tf.ModelValue(k, sb, vb);
      const double length = (zb - za) * ray.Length;
      const double a = va[3] * length, b = vb[3] * length;
      if (a > 0 || b > 0)
      {
        // IntegratePiece, with the colours kept in registers (not passed through memory).
        const PieceWeights w = ComputePieceWeights(a, b);
        R += T * (w.Opacity * va[0] + w.Back * (vb[0] - va[0]));
        G += T * (w.Opacity * va[1] + w.Back * (vb[1] - va[1]));
        B += T * (w.Opacity * va[2] + w.Back * (vb[2] - va[2]));
        A += T * w.Opacity;
        T *= w.Transmittance;
        ++pieces;
      }
      za = zb;
      sa = sb;
      if (T <= stopT)
      {
        ray.Done = true;
        break;
      }
      if (k == kEnd)
      {
        break;
      }
      k += step;
      tf.ModelValue(k, sa, va);
    }
    ray.R = R;
    ray.G = G;
    ray.B = B;
    ray.A = A;
    ray.T = T;
    ray.ZLast = ray.Done ? static_cast<float>(za) : s.ZOut;
  }
  return pieces;
}
} // namespace hvr
