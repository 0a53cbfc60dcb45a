#include "HvrTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hvr
{
namespace
{
// The largest attenuation per unit length of a table: float's largest value over 2^10, so
// that interpolating between entries (e0 + f (e1 - e0)) and a length of up to 2^10 per
// sample stay finite. A slab of 10^-30 of a world unit is still opaque at it.
constexpr double MaxAttenuation = std::numeric_limits<float>::max() / 1024.0;
} // namespace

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
    hi = lo + std::max(1.0, std::fabs(lo) * 1e-6); // constant field: everything maps to entry 0
  }
  // The coordinate's pre-scale P (Coordinate): 1, or a power of two (a normal float) that
  // brings the width near 1 when an end or the width is beyond 2^+-100.
  const double width = hi - lo;
  const double big = std::ldexp(1.0, 100), small = std::ldexp(1.0, -100);
  const double P = std::fabs(lo) < big && std::fabs(hi) < big && width > small && width < big
    ? 1.0
    : std::ldexp(1.0, std::min(std::max(-std::ilogb(width), -126), 126));
  const double scale = (n - 1) / (width * P);
  const float most = std::numeric_limits<float>::max();
  if (!(std::fabs(lo) <= most && std::fabs(hi) <= most && std::fabs(lo * P) <= most &&
        scale >= std::numeric_limits<float>::min() && scale <= most))
  {
    return false; // an end beyond float's range (the scalars are floats), or a width it cannot
                  // scale
  }
  this->Lo = lo;
  this->Hi = hi;
  this->PreScaleF = static_cast<float>(P);
  this->LoF = static_cast<float>(lo * P);
  this->ScaleF = static_cast<float>(scale);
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
    this->Tau[i] = static_cast<float>(std::min<double>(a / unitDistance, MaxAttenuation));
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
  // The default model: the table's entries.
  this->UnitDistance = unitDistance;
  this->OwnModel = false;
  this->ModelX.resize(n);
  this->ModelV.resize(4 * n);
  for (size_t i = 0; i < n; ++i)
  {
    this->ModelX[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
    for (int c = 0; c < 4; ++c)
    {
      this->ModelV[4 * i + c] = this->Entries[4 * i + c];
    }
  }
  this->NextVisible.assign(n + 1, static_cast<int>(n));
  for (size_t i = n; i-- > 0;)
  {
    this->NextVisible[i] = this->Tau[i] > 0 ? static_cast<int>(i) : this->NextVisible[i + 1];
  }
  this->SetModelTables();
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
  const bool table = this->NextVisible[i0] <= i1;
  if (!this->OwnModel || table)
  {
    return table;
  }
  // Own model: visible if the table is (sampled mode samples the table) or the model is
  // (exact mode integrates it) within one table spacing of [x0, x1], far more than the
  // rounding of the coordinates. (It was one model interval more on each side, which culled
  // nothing of a medium preset's transparent tenth: 31M of 57M exact segments at Enzo 1M.)
  const double s0 = this->Lo + (x0 - 1) / this->ScaleF, s1 = this->Lo + (x1 + 1) / this->ScaleF;
  const int k0 = this->ModelInterval(s0), k1 = this->ModelInterval(s1);
  return this->ModelNextVisible[k0] <= k1 + 1;
}

bool TransferFunction::SetModel(const std::vector<double>& x, const std::vector<double>& rgba)
{
  const size_t m = x.size();
  if (m < 2 || rgba.size() != 4 * m || this->Tau.empty())
  {
    return false;
  }
  for (size_t i = 0; i < m; ++i)
  {
    if (!std::isfinite(x[i]) || (i > 0 && !(x[i] > x[i - 1])))
    {
      return false;
    }
  }
  this->ModelX = x;
  this->ModelV.resize(4 * m);
  for (size_t i = 0; i < m; ++i)
  {
    for (int c = 0; c < 4; ++c)
    {
      const double v = rgba[4 * i + c];
      const double clamped = std::isfinite(v) ? std::min(std::max(v, 0.0), 1.0) : 0.0;
      this->ModelV[4 * i + c] = c < 3 ? clamped : clamped / this->UnitDistance;
    }
  }
  this->SetModelTables();
  this->OwnModel = true;
  return true;
}

// The look-up tables of the model: the bins of BinnedModelInterval (about four per interval,
// each the interval of its lower edge), the next visible breakpoint and the count of
// transparent intervals.
void TransferFunction::SetModelTables()
{
  const std::vector<double>& x = this->ModelX;
  const size_t m = x.size();
  const int bins = static_cast<int>(std::min<size_t>(std::max<size_t>(4 * m, 64), 4096));
  const double width = (x.back() - x.front()) / bins;
  this->ModelBinScale = 1.0 / width;
  this->ModelBins.resize(bins);
  for (int j = 0; j < bins; ++j)
  {
    const auto it = std::upper_bound(x.begin(), x.end(), x.front() + j * width);
    this->ModelBins[j] =
      std::min(std::max(static_cast<int>(it - x.begin()) - 1, 0), static_cast<int>(m) - 2);
  }
  this->ModelNextVisible.assign(m + 1, static_cast<int>(m));
  for (size_t i = m; i-- > 0;)
  {
    this->ModelNextVisible[i] =
      this->ModelV[4 * i + 3] > 0 ? static_cast<int>(i) : this->ModelNextVisible[i + 1];
  }
  this->ModelInvWidth.resize(m - 1);
  for (size_t i = 0; i + 1 < m; ++i)
  {
    // Finite even for a subnormal width: 0 times it is 0, as 0 divided by the width.
    this->ModelInvWidth[i] = std::min(1.0 / (x[i + 1] - x[i]), std::numeric_limits<double>::max());
  }
  this->ModelTransparentBefore.assign(m, 0);
  for (size_t i = 0; i + 1 < m; ++i)
  {
    this->ModelTransparentBefore[i + 1] = this->ModelTransparentBefore[i] +
      (this->ModelTransparent(static_cast<int>(i), static_cast<int>(i)) ? 1 : 0);
  }
}
} // namespace hvr
