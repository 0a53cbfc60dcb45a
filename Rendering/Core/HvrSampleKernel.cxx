// The sample kernel: a reference loop and a SIMD version compiled for several instruction
// sets (Highway's foreach_target re-includes this file once per target), chosen at run time.
#include "HvrSampleKernel.h"

#include <cmath>
#include <limits>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "HvrSampleKernel.cxx"
#include "hwy/foreach_target.h" // IWYU pragma: keep

#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"

#ifndef HVR_SAMPLE_KERNEL_ONCE
#define HVR_SAMPLE_KERNEL_ONCE
namespace hvr
{
namespace
{
// Opens a partial at `first` unless the ray's open partial ends just before it.
inline void ContinueOrOpen(RayState& ray, int32_t first, std::vector<Partial>& closed)
{
  if (!(ray.HasOpen && first == ray.Open.Last + 1))
  {
    CloseRay(ray, closed);
    ray.Open = Partial();
    ray.Open.First = first;
    ray.OpenT = 1.f;
    ray.HasOpen = true;
  }
}

// The open partial's transmittance at which the ray's opacity reaches `stop`:
// front + (1 - front)(1 - T) >= stop  <=>  T <= 1 - (stop - front) / (1 - front).
inline float StopTransmittance(float stop, float front)
{
  if (stop > 1.f)
  {
    return -1.f; // never
  }
  if (front >= stop)
  {
    return std::numeric_limits<float>::infinity(); // at the first sample
  }
  return 1.f - (stop - front) / (1.f - front);
}
} // namespace
} // namespace hvr
#endif

HWY_BEFORE_NAMESPACE();
namespace hvr
{
namespace HWY_NAMESPACE
{
namespace hn = hwy::HWY_NAMESPACE;

// Colours and transmittances exp(-tau L) of one vector of samples of scalars sv, with the
// arithmetic of TransferFunction::Lookup lane by lane.
template<class D>
HWY_INLINE void Shade(D d,
  const TransferFunction& tf,
  float length,
  const float* HWY_RESTRICT sv,
  float* HWY_RESTRICT r,
  float* HWY_RESTRICT g,
  float* HWY_RESTRICT b,
  float* HWY_RESTRICT e)
{
  const hn::RebindToSigned<D> di;
  auto x = hn::Mul(
    hn::Sub(hn::LoadU(d, sv), hn::Set(d, tf.CoordinateOffset())), hn::Set(d, tf.CoordinateScale()));
  x = hn::Min(hn::Max(x, hn::Zero(d)), hn::Set(d, static_cast<float>(tf.LastEntry())));
  auto i = hn::ConvertTo(di, x); // truncation, as static_cast<int>
  i = hn::Min(i, hn::Set(di, tf.LastEntry() - 1));
  const auto f = hn::Sub(x, hn::ConvertTo(d, i));
  const float* table = tf.EntryData();
  hn::Vec<D> e0[4], e1[4];
  const int32_t lo = hn::GetLane(hn::MinOfLanes(di, i));
  if (lo == hn::GetLane(hn::MaxOfLanes(di, i)))
  {
    // Every lane reads the same two entries (a ray's scalar changes little between samples).
    for (int c = 0; c < 4; ++c)
    {
      e0[c] = hn::Set(d, table[4 * lo + c]);
      e1[c] = hn::Set(d, table[4 * lo + 4 + c]);
    }
  }
  else
  {
    const auto base = hn::ShiftLeft<2>(i);
    for (int c = 0; c < 4; ++c)
    {
      e0[c] = hn::GatherIndex(d, table + c, base);
      e1[c] = hn::GatherIndex(d, table + 4 + c, base);
    }
  }
  auto lerp = [&](int c) { return hn::Add(e0[c], hn::Mul(f, hn::Sub(e1[c], e0[c]))); };
  hn::StoreU(lerp(0), d, r);
  hn::StoreU(lerp(1), d, g);
  hn::StoreU(lerp(2), d, b);
  hn::StoreU(hn::Exp(d, hn::Mul(hn::Neg(lerp(3)), hn::Set(d, length))), d, e);
}

// Sum of x[i] w[i] over [a, c).
template<class D>
HWY_INLINE float Dot(D d,
  const float* HWY_RESTRICT x,
  const float* HWY_RESTRICT w,
  int32_t a,
  int32_t c)
{
  const int32_t lanes = static_cast<int32_t>(hn::Lanes(d));
  auto sum = hn::Zero(d);
  for (int32_t q = a; q < c; q += lanes)
  {
    const auto m = hn::FirstN(d, static_cast<size_t>(c - q));
    sum = hn::MulAdd(hn::LoadU(d, x + q), hn::IfThenElseZero(m, hn::LoadU(d, w + q)), sum);
  }
  return hn::GetLane(hn::SumOfLanes(d, sum));
}

// The samples of a window of segments, flattened: consecutive pieces of segments, their
// scalars first, then their colours, transmittances and weights.
struct Piece
{
  int32_t Segment, From, Count, At; // samples From .. From + Count - 1 of the segment at At
};
constexpr int32_t Window = 256;

int64_t SampleRaySIMD(const TransferFunction& tf,
  const Segment* segs,
  int32_t n,
  float stop,
  RayState& ray,
  std::vector<Partial>& closed)
{
  const hn::ScalableTag<float> d;
  constexpr size_t Pad = HWY_MAX_BYTES / sizeof(float);
  HWY_ALIGN float sv[Window + Pad], r[Window + Pad], g[Window + Pad], b[Window + Pad],
    e[Window + Pad], w[Window + Pad];
  Piece pieces[Window];
  const int32_t lanes = static_cast<int32_t>(hn::Lanes(d));
  const auto iota = hn::Iota(d, 0.f);
  int64_t taken = 0;
  int32_t si = 0, sj = 0; // next sample to fill: sample sj of segment si
  while (si < n && !ray.Done)
  {
    // 1. Scalars of up to Window samples.
    int32_t fill = 0, np = 0;
    while (si < n && fill < Window)
    {
      const Segment& s = segs[si];
      const int32_t left = s.Last - s.First + 1 - sj;
      const int32_t c = left < Window - fill ? left : Window - fill;
      for (int32_t q = 0; q < c; q += lanes)
      {
        const auto j = hn::Add(iota, hn::Set(d, static_cast<float>(sj + q)));
        hn::StoreU(hn::Add(hn::Set(d, s.Value), hn::Mul(hn::Set(d, s.Slope), j)), d, sv + fill + q);
      }
      pieces[np++] = { si, sj, c, fill };
      fill += c;
      if (c == left)
      {
        ++si;
        sj = 0;
      }
      else
      {
        sj += c;
      }
    }
    for (int32_t q = fill; q < fill + lanes; ++q)
    {
      sv[q] = sv[fill - 1]; // the last vector's spare lanes read the last sample's entry
    }
    // 2. Colours and transmittances.
    for (int32_t q = 0; q < fill; q += lanes)
    {
      Shade(d, tf, ray.Length, sv + q, r + q, g + q, b + q, e + q);
    }
    // 3. Front to back: weights w = T (1 - e), T <- T e, along each partial.
    int32_t run = 0; // the open partial's first sample in the window not yet in its colour
    auto flush = [&](int32_t end)
    {
      if (ray.HasOpen && end > run)
      {
        ray.Open.R += Dot(d, r, w, run, end);
        ray.Open.G += Dot(d, g, w, run, end);
        ray.Open.B += Dot(d, b, w, run, end);
      }
      run = end;
    };
    float stopT = StopTransmittance(stop, ray.Front);
    for (int32_t p = 0; p < np && !ray.Done; ++p)
    {
      const Piece& pc = pieces[p];
      const Segment& s = segs[pc.Segment];
      if (pc.From == 0 && !(ray.HasOpen && s.First == ray.Open.Last + 1))
      {
        flush(pc.At);
        ContinueOrOpen(ray, s.First, closed);
        stopT = StopTransmittance(stop, ray.Front);
      }
      float T = ray.OpenT;
      int32_t l = pc.At;
      const int32_t end = pc.At + pc.Count;
      for (; l < end; ++l)
      {
        w[l] = T * (1.f - e[l]);
        T *= e[l];
        if (T <= stopT)
        {
          ray.Done = true;
          ++l;
          break;
        }
      }
      const int32_t count = l - pc.At;
      ray.OpenT = T;
      ray.Open.A = 1.f - T;
      ray.Open.Last = s.First + pc.From + count - 1;
      taken += count;
      if (ray.Done)
      {
        flush(l);
      }
    }
    if (!ray.Done)
    {
      flush(fill);
    }
  }
  return taken;
}

const char* TargetName()
{
  return hwy::TargetName(HWY_TARGET);
}
} // namespace HWY_NAMESPACE
} // namespace hvr
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace hvr
{
HWY_EXPORT(SampleRaySIMD);
HWY_EXPORT(TargetName);

int64_t SampleRay(const TransferFunction& tf,
  const Segment* segments,
  int32_t n,
  float stop,
  RayState& ray,
  std::vector<Partial>& closed)
{
  return HWY_DYNAMIC_DISPATCH(SampleRaySIMD)(tf, segments, n, stop, ray, closed);
}

const char* SampleKernelTarget()
{
  return HWY_DYNAMIC_DISPATCH(TargetName)();
}

void CloseRay(RayState& ray, std::vector<Partial>& closed)
{
  if (ray.HasOpen)
  {
    if (ray.Open.A > 0.f)
    {
      closed.push_back(ray.Open);
      ray.Front += (1.f - ray.Front) * ray.Open.A;
    }
    ray.HasOpen = false;
  }
}

int64_t SampleRayReference(const TransferFunction& tf,
  const Segment* segs,
  int32_t n,
  float stop,
  RayState& ray,
  std::vector<Partial>& closed)
{
  int64_t taken = 0;
  for (int32_t i = 0; i < n && !ray.Done; ++i)
  {
    const Segment& s = segs[i];
    ContinueOrOpen(ray, s.First, closed);
    Partial& p = ray.Open;
    for (int32_t k = s.First; k <= s.Last; ++k)
    {
      const float sv = s.Value + s.Slope * static_cast<float>(k - s.First);
      float r, g, b, tau;
      tf.Lookup(sv, r, g, b, tau);
      const float alpha = 1.f - std::exp(-tau * ray.Length);
      AddSample(p, r, g, b, alpha);
      p.Last = k;
      ++taken;
      if (ray.Front + (1.f - ray.Front) * p.A >= stop)
      {
        ray.Done = true;
        break;
      }
    }
    ray.OpenT = 1.f - p.A;
  }
  return taken;
}
} // namespace hvr
#endif
