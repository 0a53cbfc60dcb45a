#include "HvrCompositor.h"

#include <algorithm>
#include <atomic>

namespace hvr
{
int64_t CompositePixel(Partial* begin, Partial* end, float acc[4])
{
  auto byStart = [](const Partial& a, const Partial& b) { return a.ZStart < b.ZStart; };
  if (!std::is_sorted(begin, end, byStart))
  {
    std::sort(begin, end, byStart);
  }
  int64_t overlaps = 0;
  float last = 0;
  bool any = false;
  double sum[4] = { acc[0], acc[1], acc[2], acc[3] };
  for (Partial* p = begin; p != end; ++p)
  {
    if (any && p->ZStart < last - PartialDepthTolerance)
    {
      ++overlaps;
    }
    CompositeBehind(sum, *p);
    last = std::max(last, p->ZEnd);
    any = true;
  }
  for (int c = 0; c < 4; ++c)
  {
    acc[c] = static_cast<float>(sum[c]);
  }
  return overlaps;
}

void CompositePartials(PartialImage& in,
  const ParallelFor& pfor,
  std::vector<float>& rgba,
  CompositeStats& stats)
{
  const int64_t npix = static_cast<int64_t>(in.Width) * in.Height;
  rgba.assign(4 * static_cast<size_t>(npix), 0.f);
  stats = CompositeStats();
  stats.Partials = static_cast<int64_t>(in.Partials.size());
  if (npix == 0 || in.Offsets.size() != static_cast<size_t>(npix + 1))
  {
    return;
  }
  std::atomic<int64_t> overlaps(0);
  Partial* data = in.Partials.data();
  pfor(npix,
    4096,
    [&](int64_t b, int64_t e)
    {
      int64_t local = 0;
      for (int64_t p = b; p < e; ++p)
      {
        local += CompositePixel(data + in.Offsets[p], data + in.Offsets[p + 1], &rgba[4 * p]);
      }
      overlaps += local;
    });
  stats.Overlaps = overlaps.load();
}
} // namespace hvr
