// The sample kernel: a reference loop and a SIMD version compiled for several instruction
// sets (Highway's foreach_target re-includes this file once per target), chosen at run time.
#include "HvrSampleKernel.h"

#include <algorithm>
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
  if (!(ray.HasOpen && first == ray.Last + 1))
  {
    CloseRay(ray, closed);
    ray.R = ray.G = ray.B = ray.A = 0;
    ray.T = 1;
    ray.First = first;
    ray.HasOpen = true;
  }
}

// The open partial's opacity at which the ray's reaches `stop`:
// front + (1 - front) A >= stop  <=>  A >= (stop - front) / (1 - front).
inline double StopOpacity(float stop, double front)
{
  if (stop > 1.f)
  {
    return 2; // never
  }
  if (front >= stop)
  {
    return -std::numeric_limits<double>::infinity(); // at the first sample
  }
  return (stop - front) / (1 - front);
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

// Colours and log transmittances -tau L of one vector of samples of scalars sv, with the
// arithmetic of TransferFunction::Lookup lane by lane.
template<class D>
HWY_INLINE void Shade(D d,
  const TransferFunction& tf,
  float length,
  const float* HWY_RESTRICT sv,
  float* HWY_RESTRICT r,
  float* HWY_RESTRICT g,
  float* HWY_RESTRICT b,
  float* HWY_RESTRICT nl)
{
  const hn::RebindToSigned<D> di;
  // (s P - lo P) fused: s P is exact, so this is the rounding of Coordinate's two steps.
  auto x = hn::Mul(
    hn::MulSub(
      hn::LoadU(d, sv), hn::Set(d, tf.CoordinatePreScale()), hn::Set(d, tf.CoordinateOffset())),
    hn::Set(d, tf.CoordinateScale()));
  x = hn::Min(hn::Max(x, hn::Zero(d)), hn::Set(d, static_cast<float>(tf.LastEntry())));
  auto i = hn::ConvertTo(di, x); // truncation, as static_cast<int>
  i = hn::Min(i, hn::Set(di, tf.LastEntry() - 1));
  const auto f = hn::Sub(x, hn::ConvertTo(d, i));
  hn::Vec<D> e0[4], e1[4], step[4];
  bool stepped[4] = { false, false, false, false };
  const int32_t lo = hn::GetLane(hn::MinOfLanes(di, i));
  const int32_t span = hn::GetLane(hn::MaxOfLanes(di, i)) - lo;
  if (span == 0)
  {
    // Every lane reads the same two entries (a ray's scalar changes little between samples).
    for (int c = 0; c < 4; ++c)
    {
      const float* ch = tf.ChannelData(c) + lo;
      e0[c] = hn::Set(d, ch[0]);
      e1[c] = hn::Set(d, ch[1]);
    }
  }
  else if (span + 1 < static_cast<int32_t>(hn::Lanes(d)))
  {
    // The lanes' entries lie within one vector of the table: permutes, not gathers.
    const auto at = hn::IndicesFromVec(d, hn::Sub(i, hn::Set(di, lo)));
    for (int c = 0; c < 4; ++c)
    {
      const float* ch = tf.ChannelData(c) + lo;
      e0[c] = hn::TableLookupLanes(hn::LoadU(d, ch), at);
      e1[c] = hn::TableLookupLanes(hn::LoadU(d, ch + 1), at);
    }
  }
#if HWY_TARGET == HWY_SCALAR
  else
  {
    for (int c = 0; c < 4; ++c)
    {
      e0[c] = hn::GatherIndex(d, tf.ChannelData(c), i);
      e1[c] = hn::GatherIndex(d, tf.ChannelData(c) + 1, i);
    }
  }
#else
  else
  {
    // One 64-bit gather per lane and channel fetches both ends (v_i, v_i+1 - v_i) of the
    // interpolation: half the loads of two 32-bit gathers.
    const hn::Half<D> dh;
    const hn::Rebind<double, decltype(dh)> d64;
    const hn::Rebind<int64_t, decltype(dh)> di64;
    const hn::Half<decltype(di)> dih;
    const auto iLo = hn::PromoteTo(di64, hn::LowerHalf(dih, i));
    const auto iHi = hn::PromoteTo(di64, hn::UpperHalf(dih, i));
    for (int c = 0; c < 4; ++c)
    {
      const double* pairs = reinterpret_cast<const double*>(tf.PairData(c));
      const auto lo64 = hn::BitCast(d, hn::GatherIndex(d64, pairs, iLo));
      const auto hi64 = hn::BitCast(d, hn::GatherIndex(d64, pairs, iHi));
      e0[c] = hn::ConcatEven(d, hi64, lo64);
      step[c] = hn::ConcatOdd(d, hi64, lo64);
      stepped[c] = true;
    }
  }
#endif
  auto lerp = [&](int c)
  { return hn::Add(e0[c], hn::Mul(f, stepped[c] ? step[c] : hn::Sub(e1[c], e0[c]))); };
  hn::StoreU(lerp(0), d, r);
  hn::StoreU(lerp(1), d, g);
  hn::StoreU(lerp(2), d, b);
  hn::StoreU(hn::Mul(hn::Neg(lerp(3)), hn::Set(d, length)), d, nl);
}

// expm1(P) for log transmittances P <= 0 (prefix sums of -tau L). A vector of optical depth
// below 2^-7 (the faint samples of most rays) by the series P + P^2 (1/2 + P/6) (the dropped
// P^4/24 is below 2e-8 of P), else by exp(P) - 1 (whose absolute error, 6e-8, is then below
// 1e-5 of the vector's opacity). Highway's Expm1 made a frame 13% slower than this (Enzo 1M,
// 1024^2, 512 samples); the series is cheaper than exp.
template<class D>
HWY_INLINE hn::Vec<D> Expm1OfDepth(D d, hn::Vec<D> P)
{
  constexpr float Faint = -1.f / 128;
  if (hn::AllTrue(d, hn::Gt(P, hn::Set(d, Faint))))
  {
    const auto h = hn::MulAdd(P, hn::Set(d, 1.f / 6), hn::Set(d, 0.5f));
    return hn::MulAdd(hn::Mul(P, P), h, P);
  }
  return hn::Sub(hn::Exp(d, P), hn::Set(d, 1.f));
}

// Inclusive prefix sums of the lanes (Hillis-Steele: log2(lanes) shifted adds).
template<class D>
struct LaneScan
{
  static constexpr size_t MaxLanes = HWY_MAX_BYTES / sizeof(float);
  using Indices = decltype(hn::SetTableIndices(D(), static_cast<const int32_t*>(nullptr)));
  Indices Shift[8];
  hn::Mask<D> Keep[8];
  int Steps = 0;
  explicit LaneScan(D d)
  {
    const int lanes = static_cast<int>(hn::Lanes(d));
    const auto iota = hn::Iota(d, 0.f);
    for (int k = 1; k < lanes; k *= 2)
    {
      int32_t idx[MaxLanes];
      for (int l = 0; l < lanes; ++l)
      {
        idx[l] = l >= k ? l - k : 0;
      }
      this->Shift[this->Steps] = hn::SetTableIndices(d, idx);
      this->Keep[this->Steps] = hn::Ge(iota, hn::Set(d, static_cast<float>(k)));
      ++this->Steps;
    }
  }
  hn::Vec<D> Inclusive(hn::Vec<D> x) const
  {
    for (int s = 0; s < this->Steps; ++s)
    {
      x = hn::Add(x, hn::IfThenElseZero(this->Keep[s], hn::TableLookupLanes(x, this->Shift[s])));
    }
    return x;
  }
  /// Lanes moved up by one, lane 0 set to `first`.
  hn::Vec<D> Previous(D d, hn::Vec<D> x, float first) const
  {
    return this->Steps
      ? hn::IfThenElse(this->Keep[0], hn::TableLookupLanes(x, this->Shift[0]), hn::Set(d, first))
      : hn::Set(d, first);
  }
};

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
    nl[Window + Pad], tr[Pad];
  static const LaneScan<decltype(d)> scan(d); // index tables: once, not per ray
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
      Shade(d, tf, ray.Length, sv + q, r + q, g + q, b + q, nl + q);
    }
    // 3. Front to back, a run of contiguous pieces (one partial) at a time. Within a vector,
    // the opacity of its samples 0 .. l by themselves is E_l = -expm1(prefix sum of -tau L)
    // (exact however faint: 1 - exp would round it to 0 below 6e-8), the partial's opacity
    // after sample l is A + (1 - A) E_l and a sample's weight the opacity it adds; A (double)
    // takes the vector's share at its end. Lanes past the run add nothing (their -tau L is
    // zero). M holds expm1 = -E.
    int32_t p = 0;
    while (p < np && !ray.Done)
    {
      const Segment& s0 = segs[pieces[p].Segment];
      if (pieces[p].From == 0 && !(ray.HasOpen && s0.First == ray.Last + 1))
      {
        ContinueOrOpen(ray, s0.First, closed);
      }
      int32_t q = p + 1;
      while (q < np &&
        (pieces[q].From != 0 ||
          segs[pieces[q].Segment].First == segs[pieces[q - 1].Segment].Last + 1))
      {
        ++q;
      }
      const int32_t a = pieces[p].At, end = pieces[q - 1].At + pieces[q - 1].Count;
      const auto stopA = hn::Set(d, static_cast<float>(StopOpacity(stop, ray.Front)));
      double A = ray.A;
      auto sumR = hn::Zero(d), sumG = hn::Zero(d), sumB = hn::Zero(d);
      int32_t last = end - 1; // window position of the last sample taken
      for (int32_t j = a; j < end; j += lanes)
      {
        const auto valid = hn::FirstN(d, static_cast<size_t>(end - j));
        const auto x = hn::IfThenElseZero(valid, hn::LoadU(d, nl + j));
        const auto M = Expm1OfDepth(d, scan.Inclusive(x));
        const float t = static_cast<float>(1.0 - A); // the partial's transmittance so far
        auto w = hn::Mul(hn::Set(d, -t), hn::Sub(M, scan.Previous(d, M, 0.f)));
        hn::Store(M, d, tr);
        const auto opacity = hn::NegMulAdd(hn::Set(d, t), M, hn::Set(d, static_cast<float>(A)));
        const auto stopping = hn::And(valid, hn::Ge(opacity, stopA));
        int32_t lastLane = end - j < lanes ? end - j - 1 : lanes - 1;
        if (!hn::AllFalse(d, stopping))
        {
          lastLane = static_cast<int32_t>(hn::FindFirstTrue(d, stopping));
          w = hn::IfThenElseZero(hn::Le(iota, hn::Set(d, static_cast<float>(lastLane))), w);
          ray.Done = true;
        }
        // Lanes past the run may be past what was shaded: never let them in, not even as 0 x NaN.
        sumR = hn::MulAdd(hn::IfThenElseZero(valid, hn::LoadU(d, r + j)), w, sumR);
        sumG = hn::MulAdd(hn::IfThenElseZero(valid, hn::LoadU(d, g + j)), w, sumG);
        sumB = hn::MulAdd(hn::IfThenElseZero(valid, hn::LoadU(d, b + j)), w, sumB);
        A -= static_cast<double>(t) * tr[lastLane];
        if (ray.Done)
        {
          last = j + lastLane;
          break;
        }
      }
      ray.R += hn::GetLane(hn::SumOfLanes(d, sumR));
      ray.G += hn::GetLane(hn::SumOfLanes(d, sumG));
      ray.B += hn::GetLane(hn::SumOfLanes(d, sumB));
      ray.A = A;
      // The sample the run ended on.
      int32_t k = p;
      while (k + 1 < q && pieces[k + 1].At <= last)
      {
        ++k;
      }
      ray.Last = segs[pieces[k].Segment].First + pieces[k].From + (last - pieces[k].At);
      taken += last - a + 1;
      p = q;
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
    Partial p;
    p.R = static_cast<float>(ray.R);
    p.G = static_cast<float>(ray.G);
    p.B = static_cast<float>(ray.B);
    p.A = static_cast<float>(std::min(ray.A, 1.0));
    if (p.A > 0.f)
    {
      if (ray.Exact)
      {
        auto t = [&](float z) {
          return static_cast<float>(
            std::min(std::max((z - ray.DepthBegin) * ray.DepthScale, 0.0), 1.0));
        };
        p.ZStart = t(ray.ZFirst);
        p.ZEnd = t(ray.ZLast);
      }
      else
      {
        p.ZStart = static_cast<float>(static_cast<double>(ray.First) / ray.Samples);
        p.ZEnd = static_cast<float>(static_cast<double>(ray.Last + 1) / ray.Samples);
      }
      closed.push_back(p);
      ray.Front += (1 - ray.Front) * std::min(ray.A, 1.0);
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
    for (int32_t k = s.First; k <= s.Last; ++k)
    {
      const float sv = s.Value + s.Slope * static_cast<float>(k - s.First);
      float r, g, b, tau;
      tf.Lookup(sv, r, g, b, tau);
      const float alpha = -std::expm1(-tau * ray.Length);
      const double w = (1 - ray.A) * alpha; // AddSample, in double
      ray.R += w * r;
      ray.G += w * g;
      ray.B += w * b;
      ray.A += w;
      ray.Last = k;
      ++taken;
      if (ray.Front + (1 - ray.Front) * ray.A >= stop)
      {
        ray.Done = true;
        break;
      }
    }
  }
  return taken;
}
} // namespace hvr
#endif
