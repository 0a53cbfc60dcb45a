#include "HvrAutoSamples.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace hvr
{
namespace
{
constexpr int Bins = SampleNeeds::BinsPerSide;

/// Per-table steepness of the integrand, indexed by table coordinate: the slopes (per table
/// entry) of tau and of the emissions c tau, the slope changes at the entries, and the
/// integrand's size; with range maxima by a sparse table.
class Steepness
{
public:
  explicit Steepness(const TransferFunction& tf)
  {
    const int n = tf.Size();
    const float* ch[4] = {
      tf.ChannelData(0), tf.ChannelData(1), tf.ChannelData(2), tf.ChannelData(3)
    };
    // Signed slopes of the four optical quantities (c tau for colours, tau) per interval.
    std::vector<double> slope(4 * static_cast<size_t>(std::max(n - 1, 1)), 0.0);
    this->Size.assign(static_cast<size_t>(n), 0.0);
    this->Tau.assign(static_cast<size_t>(n), 0.0);
    for (int i = 0; i < n; ++i)
    {
      const double tau = ch[3][i];
      this->Tau[i] = tau;
      this->Size[i] = std::max({ tau, ch[0][i] * tau, ch[1][i] * tau, ch[2][i] * tau });
    }
    this->Slope.assign(static_cast<size_t>(std::max(n - 1, 1)), 0.0);
    for (int j = 0; j + 1 < n; ++j)
    {
      double m = 0;
      for (int q = 0; q < 4; ++q)
      {
        const double a = q == 3 ? 1.0 : static_cast<double>(ch[q][j]);
        const double b = q == 3 ? 1.0 : static_cast<double>(ch[q][j + 1]);
        const double s = b * ch[3][j + 1] - a * ch[3][j];
        slope[4 * j + q] = s;
        m = std::max(m, std::fabs(s));
      }
      this->Slope[j] = m;
    }
    // Kinks at interior entries, prefix-summed: KinkSum[i] = sum of kinks at entries 1..i.
    this->KinkSum.assign(static_cast<size_t>(n) + 1, 0.0);
    for (int i = 1; i < n; ++i)
    {
      double k = 0;
      if (i + 1 < n)
      {
        for (int q = 0; q < 4; ++q)
        {
          k = std::max(k, std::fabs(slope[4 * i + q] - slope[4 * (i - 1) + q]));
        }
      }
      this->KinkSum[i] = this->KinkSum[i - 1] + k;
    }
    this->KinkSum[n] = this->KinkSum[n - 1];
    BuildMax(this->Slope, this->SlopeMax);
    BuildMax(this->Tau, this->TauMax);
  }

  /// Largest slope over the intervals met by table coordinates [x0, x1].
  double MaxSlope(double x0, double x1) const
  {
    const int last = static_cast<int>(this->Slope.size()) - 1;
    const int i0 = std::min(static_cast<int>(x0), last);
    const int i1 = std::min(std::max(static_cast<int>(std::ceil(x1)) - 1, i0), last);
    return Query(this->SlopeMax, i0, i1);
  }
  /// Largest tau over [x0, x1] (at an entry or an end: the table is linear between).
  double MaxTau(double x0, double x1) const
  {
    const int last = static_cast<int>(this->Tau.size()) - 1;
    return Query(this->TauMax,
      std::min(static_cast<int>(x0), last),
      std::min(static_cast<int>(std::ceil(x1)), last));
  }
  /// Sum of the slope changes at the entries strictly inside (x0, x1).
  double Kinks(double x0, double x1) const
  {
    const int n = static_cast<int>(this->Tau.size());
    const int i0 = std::min(static_cast<int>(std::floor(x0)), n - 1);
    const int i1 = std::min(static_cast<int>(std::ceil(x1)) - 1, n - 1);
    return i1 > i0 ? this->KinkSum[i1] - this->KinkSum[i0] : 0.0;
  }
  double TauAt(double x) const
  {
    const int i =
      std::min(static_cast<int>(std::lround(x)), static_cast<int>(this->Tau.size()) - 1);
    return this->Tau[std::max(i, 0)];
  }
  /// The integrand's size at table coordinate x (for jumps).
  double SizeAt(double x) const
  {
    const int i =
      std::min(static_cast<int>(std::lround(x)), static_cast<int>(this->Size.size()) - 1);
    return this->Size[std::max(i, 0)];
  }

private:
  static void BuildMax(const std::vector<double>& v, std::vector<std::vector<double>>& t)
  {
    t.assign(1, v);
    for (size_t w = 1; 2 * w <= v.size(); w *= 2)
    {
      const std::vector<double>& prev = t.back();
      std::vector<double> next(v.size() - 2 * w + 1);
      for (size_t i = 0; i < next.size(); ++i)
      {
        next[i] = std::max(prev[i], prev[i + w]);
      }
      t.push_back(std::move(next));
    }
  }
  static double Query(const std::vector<std::vector<double>>& t, int i0, int i1)
  {
    i0 = std::max(i0, 0);
    if (i1 < i0)
    {
      return 0.0;
    }
    int level = 0;
    while ((2 << level) <= i1 - i0 + 1)
    {
      ++level;
    }
    return std::max(t[level][i0], t[level][i1 + 1 - (1 << level)]);
  }

  std::vector<double> Size, Tau, Slope, KinkSum;
  std::vector<std::vector<double>> SlopeMax, TauMax;
};

/// Gradient (table entries per world length, view space) of the scalar coordinates x over a
/// tet; zero for a degenerate one.
void Gradient(const double* const v[4], const double x[4], double grad[3])
{
  double e[3][3];
  for (int k = 0; k < 3; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      e[k][c] = v[k + 1][c] - v[0][c];
    }
  }
  auto cross = [](const double* a, const double* b, double* o)
  {
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
  };
  double c23[3], c31[3], c12[3];
  cross(e[1], e[2], c23);
  cross(e[2], e[0], c31);
  cross(e[0], e[1], c12);
  const double det = e[0][0] * c23[0] + e[0][1] * c23[1] + e[0][2] * c23[2];
  for (int c = 0; c < 3; ++c)
  {
    grad[c] = std::fabs(det) > 0
      ? ((x[1] - x[0]) * c23[c] + (x[2] - x[0]) * c31[c] + (x[3] - x[0]) * c12[c]) / det
      : 0.0;
  }
}

struct CellNeeds
{
  double Kinks = 0, Slope = 0, Grad[3] = { 0, 0, 0 }, Jumps = 0, Tau = 0, Depth = 0;
  double Front = 0, FrontJump = 0, Back = 0, BackJump = 0;
};

struct BinGrid
{
  int W = 1, H = 1, BW = 1, BH = 1;
  BinGrid(const View& view)
    : W(view.Width())
    , H(view.Height())
    , BW((view.Width() + Bins - 1) / Bins)
    , BH((view.Height() + Bins - 1) / Bins)
  {
  }
  /// Adds a cell with inclusive pixel bounds to the bins it touches, by the share of its
  /// projected area (half its bounding box) in each.
  void Add(const VisibleCell& c, const CellNeeds& n, SampleNeeds& out) const
  {
    using F = SampleNeeds::Field;
    const int x0 = std::max<int>(c.X0, 0), x1 = std::min<int>(c.X1, this->W - 1);
    const int y0 = std::max<int>(c.Y0, 0), y1 = std::min<int>(c.Y1, this->H - 1);
    if (x1 < x0 || y1 < y0)
    {
      return;
    }
    const double binArea = static_cast<double>(this->BW) * this->BH;
    const double g2 = n.Grad[0] * n.Grad[0] + n.Grad[1] * n.Grad[1] + n.Grad[2] * n.Grad[2];
    for (int by = y0 / this->BH; by <= y1 / this->BH; ++by)
    {
      const int oy = std::min(y1, (by + 1) * this->BH - 1) - std::max(y0, by * this->BH) + 1;
      for (int bx = x0 / this->BW; bx <= x1 / this->BW; ++bx)
      {
        const int ox = std::min(x1, (bx + 1) * this->BW - 1) - std::max(x0, bx * this->BW) + 1;
        const double w = 0.5 * ox * oy / binArea;
        const int bin = by * Bins + bx;
        out.At(bin, F::Kinks) += w * n.Kinks;
        out.At(bin, F::Slope) += w * n.Slope;
        out.At(bin, F::GradX) += w * n.Slope * n.Grad[0];
        out.At(bin, F::GradY) += w * n.Slope * n.Grad[1];
        out.At(bin, F::GradZ) += w * n.Slope * n.Grad[2];
        out.At(bin, F::GradNorm) += w * n.Slope * g2;
        out.At(bin, F::Jumps) += w * n.Jumps;
        out.At(bin, F::Depth) += w * n.Depth;
        out.At(bin, F::Opacity) = std::max(out.At(bin, F::Opacity), n.Tau);
        if (n.Front < out.At(bin, F::Front))
        {
          out.At(bin, F::Front) = n.Front;
          out.At(bin, F::FrontJump) = n.FrontJump;
        }
        if (n.Back > out.At(bin, F::Back))
        {
          out.At(bin, F::Back) = n.Back;
          out.At(bin, F::BackJump) = n.BackJump;
        }
      }
    }
  }
};

CellNeeds MeasureCell(const TetMesh& mesh,
  const TransferFunction& tf,
  const Steepness& steep,
  const double* vp,
  double length,
  const VisibleCell& c)
{
  CellNeeds n;
  const int64_t t = c.Tet();
  const double* v[4];
  double x[4];
  int front = 0, back = 0;
  for (int k = 0; k < 4; ++k)
  {
    const int64_t p = mesh.PointId(t, k);
    v[k] = vp + 3 * p;
    x[k] = tf.Coordinate(mesh.Scalars[mesh.CellScalars ? t : p]);
    front = v[k][2] < v[front][2] ? k : front;
    back = v[k][2] > v[back][2] ? k : back;
  }
  const double lo = std::min({ x[0], x[1], x[2], x[3] });
  const double hi = std::max({ x[0], x[1], x[2], x[3] });
  n.Tau = steep.MaxTau(lo, hi);
  n.Front = c.ZMin;
  n.Back = c.ZMax;
  n.Depth = (steep.TauAt(x[0]) + steep.TauAt(x[1]) + steep.TauAt(x[2]) + steep.TauAt(x[3])) / 4 *
    (c.ZMax - c.ZMin) / 2 * length;
  n.FrontJump = steep.SizeAt(x[front]);
  n.BackJump = steep.SizeAt(x[back]);
  if (mesh.CellScalars)
  {
    n.Jumps = steep.SizeAt(lo); // a face on entry and one on exit, each shared
    return n;
  }
  Gradient(v, x, n.Grad);
  const double g = std::sqrt(n.Grad[0] * n.Grad[0] + n.Grad[1] * n.Grad[1] + n.Grad[2] * n.Grad[2]);
  n.Kinks = g * steep.Kinks(lo, hi);
  n.Slope = steep.MaxSlope(lo, hi);
  return n;
}
} // namespace

void SampleNeeds::Clear()
{
  this->Bins.assign(static_cast<size_t>(BinsPerSide) * BinsPerSide * Fields, 0.0);
  for (int b = 0; b < BinsPerSide * BinsPerSide; ++b)
  {
    this->At(b, Front) = std::numeric_limits<double>::infinity();
    this->At(b, Back) = -std::numeric_limits<double>::infinity();
  }
}

void SampleNeeds::Merge(const SampleNeeds& o)
{
  for (int b = 0; b < BinsPerSide * BinsPerSide; ++b)
  {
    for (int f : { Kinks, Slope, GradX, GradY, GradZ, GradNorm, Jumps, Depth })
    {
      this->At(b, static_cast<Field>(f)) += o.At(b, static_cast<Field>(f));
    }
    this->At(b, Opacity) = std::max(this->At(b, Opacity), o.At(b, Opacity));
    if (o.At(b, Front) < this->At(b, Front))
    {
      this->At(b, Front) = o.At(b, Front);
      this->At(b, FrontJump) = o.At(b, FrontJump);
    }
    if (o.At(b, Back) > this->At(b, Back))
    {
      this->At(b, Back) = o.At(b, Back);
      this->At(b, BackJump) = o.At(b, BackJump);
    }
  }
}

void ReduceSampleNeeds(SampleNeeds& needs,
  const std::function<void(double*, int, ReduceOp)>& reduce)
{
  using F = SampleNeeds::Field;
  constexpr int nb = Bins * Bins;
  const F sums[] = {
    F::Kinks, F::Slope, F::GradX, F::GradY, F::GradZ, F::GradNorm, F::Jumps, F::Depth
  };
  constexpr int ns = sizeof(sums) / sizeof(sums[0]);
  std::vector<double> v(static_cast<size_t>(ns) * nb);
  for (int b = 0; b < nb; ++b)
  {
    for (int k = 0; k < ns; ++k)
    {
      v[k * nb + b] = needs.At(b, sums[k]);
    }
  }
  reduce(v.data(), ns * nb, ReduceOp::Sum);
  std::vector<double> depth(2 * nb);
  for (int b = 0; b < nb; ++b)
  {
    for (int k = 0; k < ns; ++k)
    {
      needs.At(b, sums[k]) = v[k * nb + b];
    }
    depth[b] = needs.At(b, F::Front);
    depth[nb + b] = -needs.At(b, F::Back);
  }
  reduce(depth.data(), 2 * nb, ReduceOp::Min);
  // The jumps of the ranks that hold the front-most and back-most cells.
  std::vector<double> most(3 * nb);
  for (int b = 0; b < nb; ++b)
  {
    most[b] = needs.At(b, F::Opacity);
    most[nb + b] = needs.At(b, F::Front) == depth[b] ? needs.At(b, F::FrontJump) : 0.0;
    most[2 * nb + b] = needs.At(b, F::Back) == -depth[nb + b] ? needs.At(b, F::BackJump) : 0.0;
  }
  reduce(most.data(), 3 * nb, ReduceOp::Max);
  for (int b = 0; b < nb; ++b)
  {
    needs.At(b, F::Front) = depth[b];
    needs.At(b, F::Back) = -depth[nb + b];
    needs.At(b, F::Opacity) = most[b];
    needs.At(b, F::FrontJump) = most[nb + b];
    needs.At(b, F::BackJump) = most[2 * nb + b];
  }
}

void MeasureSampleNeeds(const TetMesh& mesh,
  const View& view,
  const TransferFunction& tf,
  const Sampler& cells,
  const ParallelFor& pfor,
  SampleNeeds& needs)
{
  needs.Clear();
  const std::vector<VisibleCell>& visible = cells.Visible();
  if (visible.empty() || !view.IsValid() || tf.Size() < 2)
  {
    return;
  }
  const Steepness steep(tf);
  const BinGrid grid(view);
  const double* vp = cells.ViewPoints();
  const double length = view.LengthPerDepth(view.Width() / 2, view.Height() / 2);
  const int64_t n = static_cast<int64_t>(visible.size());
  const int64_t chunks = std::min<int64_t>(16, (n + 4095) / 4096);
  std::vector<SampleNeeds> local(static_cast<size_t>(chunks));
  pfor(chunks,
    1,
    [&](int64_t cb, int64_t ce)
    {
      for (int64_t chunk = cb; chunk < ce; ++chunk)
      {
        SampleNeeds& out = local[chunk];
        out.Clear();
        for (int64_t i = n * chunk / chunks; i < n * (chunk + 1) / chunks; ++i)
        {
          grid.Add(visible[i], MeasureCell(mesh, tf, steep, vp, length, visible[i]), out);
        }
      }
    });
  for (const SampleNeeds& l : local)
  {
    needs.Merge(l);
  }
}

namespace
{
/// The model's error of bin i at world step h, and its three terms.
struct BinError
{
  double Kinks, Opacity, Jumps;
  double Total() const { return this->Kinks + this->Opacity + this->Jumps; }
};

BinError ErrorOf(const SampleNeeds& needs, int b, double h)
{
  using F = SampleNeeds::Field;
  const double tau = needs.At(b, F::Opacity);
  // Face kinks: the slope-weighted spread of the gradients in the bin, times the slopes.
  const double w = needs.At(b, F::Slope);
  double spread = 0;
  if (w > 0)
  {
    const double gx = needs.At(b, F::GradX) / w, gy = needs.At(b, F::GradY) / w,
                 gz = needs.At(b, F::GradZ) / w;
    spread = std::sqrt(std::max(0.0, needs.At(b, F::GradNorm) / w - gx * gx - gy * gy - gz * gz));
  }
  // Kinks spread along the ray are seen through the material in front of them: on average
  // through (1 - exp(-depth)) / depth of a ray of that optical depth.
  const double depth = needs.At(b, F::Depth);
  const double seen = std::exp(-depth);
  const double visible = depth > 1e-6 ? (1 - seen) / depth : 1.0;
  const double kinks = (needs.At(b, F::Kinks) + w * spread) * visible;
  const double jumps =
    (needs.At(b, F::Jumps) + needs.At(b, F::FrontJump) + needs.At(b, F::BackJump)) * seen;
  return { h * h * kinks / 8, h * h * tau * tau / 24, h * jumps / 2 };
}

/// Index of the bin at the quantile of the covered bins' errors at step h.
int QuantileBin(const SampleNeeds& needs,
  const std::vector<int>& covered,
  double h,
  double quantile,
  std::vector<std::pair<double, int>>& scratch)
{
  scratch.clear();
  for (int i : covered)
  {
    scratch.emplace_back(ErrorOf(needs, i, h).Total(), i);
  }
  const size_t k = std::min(scratch.size() - 1,
    static_cast<size_t>(std::ceil(quantile * static_cast<double>(scratch.size()))) - 1);
  std::nth_element(
    scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k), scratch.end());
  return scratch[k].second;
}
} // namespace

SampleChoice ChooseSamples(const SampleNeeds& needs,
  const View& view,
  double zmin,
  double zmax,
  const AutoSamplesOptions& options)
{
  SampleChoice choice;
  const int smin = std::max(1, options.MinSamples);
  const int smax = std::max(smin, options.MaxSamples);
  choice.Samples = smin;
  std::vector<int> covered;
  for (int b = 0; needs.Bins.size() == static_cast<size_t>(Bins) * Bins * SampleNeeds::Fields &&
       b < Bins * Bins;
       ++b)
  {
    if (needs.At(b, SampleNeeds::Opacity) > 0)
    {
      covered.push_back(b);
    }
  }
  if (covered.empty() || !(zmax > zmin) || !view.IsValid())
  {
    choice.Bound = "no visible cells";
    return choice;
  }
  // The longest world length per unit of view depth (at the image's corners or centre).
  double length = 0;
  const int w = view.Width() - 1, hgt = view.Height() - 1;
  const int px[5] = { 0, w, 0, w, w / 2 }, py[5] = { 0, 0, hgt, hgt, hgt / 2 };
  for (int k = 0; k < 5; ++k)
  {
    length = std::max(length, view.LengthPerDepth(px[k], py[k]));
  }
  const double span = (zmax - zmin) * length;
  const double target = std::max(options.TargetError, 1e-12);
  const double q = std::min(std::max(options.Quantile, 0.0), 1.0);
  std::vector<std::pair<double, int>> scratch;
  auto errorAt = [&](int s)
  {
    const double h = span / s;
    return ErrorOf(needs, QuantileBin(needs, covered, h, q, scratch), h);
  };
  int lo = smin, hi = smax;
  if (errorAt(smin).Total() <= target)
  {
    hi = smin;
  }
  else if (errorAt(smax).Total() > target)
  {
    lo = hi = smax;
  }
  while (lo < hi) // smallest s in [lo, hi] that meets the target (the error falls with s)
  {
    const int mid = lo + (hi - lo) / 2;
    if (errorAt(mid).Total() <= target)
    {
      hi = mid;
    }
    else
    {
      lo = mid + 1;
    }
  }
  choice.Samples = hi;
  const BinError e = errorAt(hi);
  choice.EstimatedError = e.Total();
  if (hi == smin)
  {
    choice.Bound = "minimum";
  }
  else if (hi == smax && e.Total() > target)
  {
    choice.Bound = "maximum";
  }
  else if (e.Kinks >= e.Opacity && e.Kinks >= e.Jumps)
  {
    choice.Bound = "transfer function";
  }
  else
  {
    choice.Bound = e.Opacity >= e.Jumps ? "opacity" : "jumps";
  }
  return choice;
}
} // namespace hvr
