// Transfer function table: scalar -> (r, g, b, attenuation per unit length).
//
// Opacity convention (the one of VTK's unstructured-grid ray integrators): the scalar
// opacity value a(s) of the vtkVolumeProperty, divided by the ScalarOpacityUnitDistance u,
// is an attenuation coefficient tau(s) = a(s) / u per unit of world length. A sample that
// stands for a ray segment of world length L has opacity 1 - exp(-tau L); a homogeneous slab
// of thickness D therefore has opacity 1 - exp(-a D / u), whatever the number of samples.
#ifndef HvrTransferFunction_h
#define HvrTransferFunction_h

#include <algorithm>
#include <vector>

namespace hvr
{

class TransferFunction
{
public:
  /// Build from tables sampled at n equidistant scalars over [lo, hi] (n >= 2): rgb is
  /// 3n values in [0,1], opacity n values (clamped to [0, 1]), unitDistance > 0. Any range
  /// within float's (the scalars are floats), of any width it can scale, is mapped (see
  /// Coordinate): [-3.4e38, 3.4e38] is, [0, 1e300] is not. The attenuation a / unitDistance
  /// is kept below float's largest value (opaque, never infinite: inf - inf would be NaN in
  /// the interpolation). Returns false for invalid arguments (the function then maps
  /// everything to nothing, Size() is 0, and a frame refuses it).
  bool Set(double lo,
    double hi,
    const std::vector<float>& rgb,
    const std::vector<float>& opacity,
    double unitDistance);

  int Size() const { return static_cast<int>(this->Tau.size()); }
  double RangeMin() const { return this->Lo; }
  double RangeMax() const { return this->Hi; }

  /// Continuous table coordinate of a scalar, clamped to [0, n-1]; NaN maps to 0.
  /// In float, x = (s P - lo P) (n - 1) / ((hi - lo) P) with P a power of two: 1 for ranges
  /// whose ends and width lie within 2^-100 .. 2^100 (x = (s - lo) (n-1) / (hi - lo), as
  /// always), else 2^-e for a width of 2^e (within float's normal powers of two), so that
  /// neither s - lo (up to twice float's largest value) nor the scale of a very narrow range
  /// overflows: the rounding is the same (s P is exact), only the overflow is gone.
  float Coordinate(float s) const
  {
    float x = (s * this->PreScaleF - this->LoF) * this->ScaleF;
    x = x > 0.f ? x : 0.f;
    return x > this->LastF ? this->LastF : x;
  }

  /// Linear interpolation of the tables at scalar s: rgb in [0,1], tau >= 0.
  void Lookup(float s, float& r, float& g, float& b, float& tau) const
  {
    const float x = this->Coordinate(s);
    int i = static_cast<int>(x);
    i = i >= this->Last ? this->Last - 1 : i;
    const float f = x - static_cast<float>(i);
    const float* e0 = &this->Entries[4 * i];
    const float* e1 = e0 + 4;
    r = e0[0] + f * (e1[0] - e0[0]);
    g = e0[1] + f * (e1[1] - e0[1]);
    b = e0[2] + f * (e1[2] - e0[2]);
    tau = e0[3] + f * (e1[3] - e0[3]);
  }

  /// True if some scalar in [smin, smax] has non-zero opacity (exact with respect to the
  /// interpolated table, so a culled cell never had a visible sample).
  bool AnyVisible(double smin, double smax) const;
  /// The same for table coordinates x0 <= x1 (Coordinate() of the scalars).
  bool AnyVisibleCoordinates(float x0, float x1) const;

  /// @name The table as the SIMD kernels read it: entry i holds (r, g, b, tau) at
  /// EntryData()[4 i ...]; Coordinate(s) = clamp((s * CoordinatePreScale() -
  /// CoordinateOffset()) * CoordinateScale(), 0, LastEntry()).
  ///@{
  const float* EntryData() const { return this->Entries.data(); }
  /// Channel c (0..3: r, g, b, tau) of every entry, contiguous, followed by ChannelPadding
  /// copies of the last entry (so that a vector load may start at any entry).
  const float* ChannelData(int c) const { return this->Channels[c].data(); }
  static constexpr int ChannelPadding = 64;
  /// Channel c of entry i and its step to entry i + 1, (v_i, v_i+1 - v_i), as float pairs at
  /// PairData(c)[2 i ...] (one 64-bit load gives both ends of an interpolation).
  const float* PairData(int c) const { return this->Pairs[c].data(); }
  float CoordinatePreScale() const { return this->PreScaleF; }
  float CoordinateOffset() const { return this->LoF; }
  float CoordinateScale() const { return this->ScaleF; }
  int LastEntry() const { return this->Last; }
  ///@}

  /// @name The piecewise-linear model the exact integration integrates (HvrExactKernel.h):
  /// breakpoints X_0 < ... < X_m-1 (scalars) with (r, g, b, tau) at each, linear between and
  /// constant beyond the ends. Set() makes the table's entries the breakpoints (so the exact
  /// mode integrates the function the sampled mode samples); SetModel() gives the transfer
  /// function's own nodes instead (when it is piecewise linear in RGB), and then the culling
  /// (AnyVisible) keeps what the table or the model (within one table spacing) sees.
  ///@{
  /// x: m >= 2 increasing scalars; values: 4 m (r, g, b in [0, 1], opacity >= 0 per unit
  /// distance is given as the opacity a; tau = a / unitDistance as in Set()).
  bool SetModel(const std::vector<double>& x, const std::vector<double>& rgba);
  bool HasOwnModel() const { return this->OwnModel; }
  /// Interval i (0 .. m-2) with X_i <= s < X_i+1, clamped to the ends (inline: the exact
  /// kernel asks twice per segment).
  int ModelInterval(double s) const
  {
    if (this->OwnModel)
    {
      return this->BinnedModelInterval(s);
    }
    // Equidistant breakpoints.
    const int m = static_cast<int>(this->ModelX.size());
    const double x = (s - this->Lo) / (this->Hi - this->Lo) * (m - 1);
    return x > 0 ? (x < m - 1 ? static_cast<int>(x) : m - 2) : 0;
  }
  double ModelBreakpoint(int i) const { return this->ModelX[i]; }
  /// (r, g, b, tau) at s by the linear function of interval i (s clamped to [X_0, X_m-1]).
  void ModelValue(int i, double s, double out[4]) const
  {
    const double x0 = this->ModelX[i];
    const double sc = std::min(std::max(s, this->ModelX.front()), this->ModelX.back());
    const double f = std::min(std::max((sc - x0) * this->ModelInvWidth[i], 0.0), 1.0);
    const double* v0 = &this->ModelV[4 * i];
    for (int c = 0; c < 4; ++c)
    {
      out[c] = v0[c] + f * (v0[4 + c] - v0[c]);
    }
  }
  /// True if tau is zero over the intervals i0 .. i1 (i0 <= i1): at all their breakpoints.
  bool ModelTransparent(int i0, int i1) const { return this->ModelNextVisible[i0] > i1 + 1; }
  /// True if one of the intervals i0 .. i1 (clamped to 0 .. m-2) is transparent.
  bool ModelAnyTransparent(int i0, int i1) const
  {
    const int last = static_cast<int>(this->ModelX.size()) - 2;
    i0 = std::max(i0, 0);
    i1 = std::min(i1, last);
    return i0 <= i1 && this->ModelTransparentBefore[i1 + 1] > this->ModelTransparentBefore[i0];
  }
  ///@}

  /// True if every scalar maps to zero opacity.
  bool AllTransparent() const
  {
    return this->NextVisible.empty() || this->NextVisible[0] >= this->Size();
  }

private:
  // The own model's interval by uniform bins over [X_0, X_m-1] (SetModel): the bin's interval,
  // then corrected by a step each way until X_i <= s < X_i+1 (so the answer is the binary
  // search's whatever the rounding of the bin index; the search took 5% of an exact frame,
  // Enzo 200K, 512x512).
  int BinnedModelInterval(double s) const
  {
    const int m = static_cast<int>(this->ModelX.size());
    if (s != s)
    {
      return m - 2; // NaN, as std::upper_bound: nothing compares
    }
    const double* x = this->ModelX.data();
    const double u = (s - x[0]) * this->ModelBinScale;
    const int bins = static_cast<int>(this->ModelBins.size());
    int i = this->ModelBins[u > 0 ? (u < bins ? static_cast<int>(u) : bins - 1) : 0];
    while (i > 0 && x[i] > s)
    {
      --i;
    }
    while (i < m - 2 && x[i + 1] <= s)
    {
      ++i;
    }
    return i;
  }
  void SetModelTables();
  double Lo = 0, Hi = 1;
  float PreScaleF = 1, LoF = 0, ScaleF = 1, LastF = 1; // LoF = lo P, ScaleF = (n-1) / ((hi-lo) P)
  int Last = 1;
  std::vector<float> Entries; // r, g, b, tau per entry
  std::vector<float> Channels[4];
  std::vector<float> Pairs[4];
  double UnitDistance = 1;
  bool OwnModel = false;
  std::vector<double> ModelX, ModelV;      // breakpoints, and (r, g, b, tau) at each
  std::vector<int> ModelNextVisible;       // smallest j >= i with tau_j > 0, or m
  std::vector<int> ModelBins;              // own model: the interval at each bin's lower edge
  std::vector<double> ModelInvWidth;       // 1 / (X_i+1 - X_i): ModelValue multiplies
  std::vector<int> ModelTransparentBefore; // transparent intervals below i (m entries)
  double ModelBinScale = 1;                // bins per unit scalar
  std::vector<float> Tau;
  std::vector<int> NextVisible; // smallest j >= i with Tau[j] > 0, or n
};

} // namespace hvr

#endif
