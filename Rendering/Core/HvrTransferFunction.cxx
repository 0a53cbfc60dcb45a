#include "HvrTransferFunction.h"

#include <algorithm>
#include <cmath>

namespace hvr
{

bool TransferFunction::Set(double lo,
  double hi,
  const std::vector<float>& rgb,
  const std::vector<float>& opacity,
  double unitDistance)
{
  const size_t n = opacity.size();
  this->Entries.clear();
  this->Tau.clear();
  for (int c = 0; c < 4; ++c)
  {
    this->Channels[c].clear();
    this->Pairs[c].clear();
  }
  this->NextVisible.clear();
  if (n < 2 || rgb.size() != 3 * n || !(unitDistance > 0) || !std::isfinite(lo) ||
    !std::isfinite(hi))
  {
    return false;
  }
  if (!(hi > lo))
  {
    hi = lo + 1.0; // constant field: every scalar maps to entry 0
  }
  this->Lo = lo;
  this->Hi = hi;
  this->LoF = static_cast<float>(lo);
  this->ScaleF = static_cast<float>((n - 1) / (hi - lo));
  this->Last = static_cast<int>(n - 1);
  this->LastF = static_cast<float>(n - 1);
  this->Entries.resize(4 * n);
  this->Tau.resize(n);
  for (size_t i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      const float v = rgb[3 * i + c];
      this->Entries[4 * i + c] = std::isfinite(v) ? std::min(std::max(v, 0.f), 1.f) : 0.f;
    }
    float a = opacity[i];
    a = std::isfinite(a) ? std::min(std::max(a, 0.f), 1.f) : 0.f;
    this->Tau[i] = static_cast<float>(a / unitDistance);
    this->Entries[4 * i + 3] = this->Tau[i];
  }
  for (int c = 0; c < 4; ++c)
  {
    this->Pairs[c].resize(2 * n);
    for (size_t i = 0; i < n; ++i)
    {
      const float v = this->Entries[4 * i + c];
      this->Pairs[c][2 * i] = v;
      this->Pairs[c][2 * i + 1] = i + 1 < n ? this->Entries[4 * (i + 1) + c] - v : 0.f;
    }
    this->Channels[c].resize(n + ChannelPadding);
    for (size_t i = 0; i < n + ChannelPadding; ++i)
    {
      this->Channels[c][i] = this->Entries[4 * std::min(i, n - 1) + c];
    }
  }
  this->NextVisible.assign(n + 1, static_cast<int>(n));
  for (size_t i = n; i-- > 0;)
  {
    this->NextVisible[i] = this->Tau[i] > 0 ? static_cast<int>(i) : this->NextVisible[i + 1];
  }
  return true;
}

bool TransferFunction::AnyVisible(double smin, double smax) const
{
  if (this->Tau.empty() || std::isnan(smin) || std::isnan(smax))
  {
    return false;
  }
  return this->AnyVisibleCoordinates(
    this->Coordinate(static_cast<float>(smin)), this->Coordinate(static_cast<float>(smax)));
}

bool TransferFunction::AnyVisibleCoordinates(float x0, float x1) const
{
  if (this->Tau.empty())
  {
    return false;
  }
  // Entries that the interpolation can touch for scalars in [smin, smax], one more on each
  // side for the rounding of the interpolated scalar.
  const int i0 = std::max(0, static_cast<int>(std::floor(x0)) - 1);
  const int i1 = std::min(this->Last, static_cast<int>(std::ceil(x1)) + 1);
  return this->NextVisible[i0] <= i1;
}

} // namespace hvr
