#include "vtkEnzoLikeSource.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTypeInt32Array.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkEnzoLikeSource);

namespace
{
constexpr double Pi = 3.14159265358979323846;

// Platform-independent draws from std::mt19937 (the std distributions are not portable).
class Rng
{
public:
  explicit Rng(int seed)
    : Gen(static_cast<std::uint32_t>(seed))
  {
  }
  // Uniform in (0, 1).
  double Uniform() { return (static_cast<double>(this->Gen()) + 0.5) * (1.0 / 4294967296.0); }
  double Uniform(double a, double b) { return a + (b - a) * this->Uniform(); }
  // Uniform integer in [0, n).
  int Index(int n) { return static_cast<int>(this->Gen() % static_cast<std::uint32_t>(n)); }

private:
  std::mt19937 Gen;
};

struct Mode
{
  int K[3];
  double Amplitude;
  double Phase;
};

struct Halo
{
  double Centre[3];
  double Radius;
  double InvRadius2;
  double Peak;
};

struct Filament
{
  double Start[3];
  double Dir[3]; // unit vector
  double Length;
  double Width;
  double InvTwoWidth2;
  double Peak;
  double Cutoff2;   // squared distance beyond which the tube is ignored
  double BoxMin[3]; // bounding box of the segment grown by the cutoff
  double BoxMax[3];
};

// The cosmology-like density rho(u), u in [0,1]^3 (the bounds-normalised position).
class DensityModel
{
public:
  DensityModel(int seed, int numHalos, int numFilaments)
  {
    Rng rng(seed);

    // Background: long-wavelength cosine modes.
    const int numModes = 6;
    double ampSum = 0.0;
    while (static_cast<int>(this->Modes.size()) < numModes)
    {
      Mode m;
      for (int d = 0; d < 3; ++d)
      {
        m.K[d] = rng.Index(7) - 3;
      }
      const double k2 = double(m.K[0] * m.K[0] + m.K[1] * m.K[1] + m.K[2] * m.K[2]);
      const double phase = rng.Uniform(0.0, 2.0 * Pi);
      if (k2 == 0.0)
      {
        continue;
      }
      m.Amplitude = 1.0 / std::pow(k2, 0.75);
      m.Phase = phase;
      ampSum += m.Amplitude;
      this->Modes.push_back(m);
    }
    this->BackgroundScale = 0.8 / ampSum;

    // Halos: cored clumps A / (1 + (r/a)^2)^2.
    for (int h = 0; h < numHalos; ++h)
    {
      Halo halo;
      for (int d = 0; d < 3; ++d)
      {
        halo.Centre[d] = rng.Uniform(0.08, 0.92);
      }
      const double logMass = rng.Uniform(0.0, 2.0);
      halo.Radius = 0.008 * std::pow(5.0, rng.Uniform());
      halo.InvRadius2 = 1.0 / (halo.Radius * halo.Radius);
      halo.Peak = 1.0e-3 * std::pow(10.0, logMass) / (halo.Radius * halo.Radius * halo.Radius);
      this->Halos.push_back(halo);
    }

    // Filaments: Gaussian tubes from a random halo to its nearest not yet connected neighbour.
    std::vector<std::pair<int, int>> used;
    for (int f = 0; f < numFilaments && numHalos >= 2; ++f)
    {
      const int i = rng.Index(numHalos);
      const double width = 0.006 * std::pow(2.5, rng.Uniform());
      const double peak = 10.0 * std::pow(5.0, rng.Uniform());
      int best = -1;
      double bestD2 = 0.0;
      for (int j = 0; j < numHalos; ++j)
      {
        if (j == i ||
          std::find(used.begin(), used.end(), std::make_pair(std::min(i, j), std::max(i, j))) !=
            used.end())
        {
          continue;
        }
        double d2 = 0.0;
        for (int d = 0; d < 3; ++d)
        {
          const double t = this->Halos[j].Centre[d] - this->Halos[i].Centre[d];
          d2 += t * t;
        }
        if (best < 0 || d2 < bestD2)
        {
          best = j;
          bestD2 = d2;
        }
      }
      if (best < 0 || bestD2 <= 0.0)
      {
        continue;
      }
      used.emplace_back(std::min(i, best), std::max(i, best));
      Filament fil;
      fil.Length = std::sqrt(bestD2);
      fil.Width = width;
      fil.InvTwoWidth2 = 1.0 / (2.0 * width * width);
      fil.Peak = peak;
      const double cutoff = 8.0 * width;
      fil.Cutoff2 = cutoff * cutoff;
      for (int d = 0; d < 3; ++d)
      {
        const double a = this->Halos[i].Centre[d];
        const double b = this->Halos[best].Centre[d];
        fil.Start[d] = a;
        fil.Dir[d] = (b - a) / fil.Length;
        fil.BoxMin[d] = std::min(a, b) - cutoff;
        fil.BoxMax[d] = std::max(a, b) + cutoff;
      }
      this->Filaments.push_back(fil);
    }
  }

  // rho at u. Deterministic: the same u always gives the same bits.
  double Evaluate(const double u[3]) const
  {
    double s = 0.0;
    for (const Mode& m : this->Modes)
    {
      s += m.Amplitude *
        std::cos(2.0 * Pi * (m.K[0] * u[0] + m.K[1] * u[1] + m.K[2] * u[2]) + m.Phase);
    }
    double rho = 1.0 + this->BackgroundScale * s;
    for (const Halo& h : this->Halos)
    {
      const double dx = u[0] - h.Centre[0];
      const double dy = u[1] - h.Centre[1];
      const double dz = u[2] - h.Centre[2];
      const double q = 1.0 + (dx * dx + dy * dy + dz * dz) * h.InvRadius2;
      rho += h.Peak / (q * q);
    }
    for (const Filament& f : this->Filaments)
    {
      if (u[0] < f.BoxMin[0] || u[0] > f.BoxMax[0] || u[1] < f.BoxMin[1] || u[1] > f.BoxMax[1] ||
        u[2] < f.BoxMin[2] || u[2] > f.BoxMax[2])
      {
        continue;
      }
      const double r[3] = { u[0] - f.Start[0], u[1] - f.Start[1], u[2] - f.Start[2] };
      double t = r[0] * f.Dir[0] + r[1] * f.Dir[1] + r[2] * f.Dir[2];
      t = std::min(std::max(t, 0.0), f.Length);
      const double ex = r[0] - t * f.Dir[0];
      const double ey = r[1] - t * f.Dir[1];
      const double ez = r[2] - t * f.Dir[2];
      const double d2 = ex * ex + ey * ey + ez * ez;
      if (d2 < f.Cutoff2)
      {
        rho += f.Peak * std::exp(-d2 * f.InvTwoWidth2);
      }
    }
    return rho;
  }

  // Marginal of rho along `axis` at coordinate x: rho integrated over the two other axes (over
  // [0,1]^2 for the background, over the whole plane for the halos; filaments as Gaussian beads).
  void Marginal(int axis, int numSamples, std::vector<double>& m) const
  {
    m.assign(numSamples + 1, 0.0);
    const int a1 = (axis + 1) % 3;
    const int a2 = (axis + 2) % 3;
    for (int t = 0; t <= numSamples; ++t)
    {
      const double x = double(t) / numSamples;
      double s = 0.0;
      for (const Mode& mode : this->Modes)
      {
        if (mode.K[a1] == 0 && mode.K[a2] == 0)
        {
          s += mode.Amplitude * std::cos(2.0 * Pi * mode.K[axis] * x + mode.Phase);
        }
      }
      double v = 1.0 + this->BackgroundScale * s;
      for (const Halo& h : this->Halos)
      {
        const double q = (x - h.Centre[axis]) / h.Radius;
        v += h.Peak * Pi * h.Radius * h.Radius / (1.0 + q * q);
      }
      m[t] = v;
    }
    for (const Filament& f : this->Filaments)
    {
      const int numBeads = std::max(1, static_cast<int>(std::ceil(f.Length / f.Width)));
      const double step = f.Length / numBeads;
      // Tube mass per unit length is Peak * 2 pi w^2; each bead spreads its share as a 1D
      // Gaussian of deviation w.
      const double beadMass = f.Peak * 2.0 * Pi * f.Width * f.Width * step;
      const double norm = beadMass / (std::sqrt(2.0 * Pi) * f.Width);
      const double reach = 8.0 * f.Width;
      for (int b = 0; b < numBeads; ++b)
      {
        const double c = f.Start[axis] + (b + 0.5) * step * f.Dir[axis];
        const int t0 = std::max(0, static_cast<int>(std::floor((c - reach) * numSamples)));
        const int t1 = std::min(numSamples, static_cast<int>(std::ceil((c + reach) * numSamples)));
        for (int t = t0; t <= t1; ++t)
        {
          const double dx = double(t) / numSamples - c;
          m[t] += norm * std::exp(-dx * dx * f.InvTwoWidth2);
        }
      }
    }
  }

private:
  std::vector<Mode> Modes;
  std::vector<Halo> Halos;
  std::vector<Filament> Filaments;
  double BackgroundScale = 0.0;
};

// Normalised coordinates u_0 = 0 < ... < u_n = 1 of the n cells along `axis`, with local width
// proportional to 1 / (1 + (ratio - 1) m(x)), m the normalised marginal (equidistribution of
// g = 1 + (ratio - 1) m).
std::vector<double> AxisCoordinates(const DensityModel& model, int axis, int n, double ratio)
{
  const int numSamples = 4096;
  std::vector<double> g;
  model.Marginal(axis, numSamples, g);
  const auto mm = std::minmax_element(g.begin(), g.end());
  const double lo = *mm.first;
  const double range = *mm.second - lo;
  for (double& v : g)
  {
    const double m = range > 0.0 ? (v - lo) / range : 0.0;
    v = 1.0 + (ratio - 1.0) * m;
  }
  std::vector<double> cum(numSamples + 1, 0.0);
  for (int t = 0; t < numSamples; ++t)
  {
    cum[t + 1] = cum[t] + 0.5 * (g[t] + g[t + 1]) / numSamples;
  }
  std::vector<double> u(n + 1);
  u[0] = 0.0;
  u[n] = 1.0;
  int t = 0;
  for (int i = 1; i < n; ++i)
  {
    const double target = cum[numSamples] * i / n;
    while (t < numSamples - 1 && cum[t + 1] < target)
    {
      ++t;
    }
    const double frac = (target - cum[t]) / (cum[t + 1] - cum[t]);
    u[i] = (t + std::min(std::max(frac, 0.0), 1.0)) / numSamples;
  }
  return u;
}

// The block of hexahedra of one piece: its inclusive point index extent in the whole grid, and
// its hexahedra and points per axis.
struct PieceBlock
{
  int Extent[6] = { 0, 0, 0, 0, 0, 0 };
  vtkIdType Hexes[3] = { 0, 0, 0 };
  vtkIdType Points[3] = { 0, 0, 0 };
};

// Physical 1D coordinates of the whole grid along each axis (res[d] + 1 of them, the last one
// exactly the upper bound), shared by all pieces.
void GridCoordinates(const DensityModel& model,
  const int res[3],
  const double bounds[6],
  double widthRatio,
  std::vector<double> coords[3])
{
  for (int d = 0; d < 3; ++d)
  {
    const std::vector<double> u = AxisCoordinates(model, d, res[d], widthRatio);
    const double b0 = bounds[2 * d];
    const double b1 = bounds[2 * d + 1];
    coords[d].resize(u.size());
    for (std::size_t i = 0; i < u.size(); ++i)
    {
      coords[d][i] = b0 + (b1 - b0) * u[i];
    }
    coords[d].back() = b1;
  }
}

// The block's points (x fastest, then y, then z) into xyz and log10 of the density at them into
// rho, one k-plane at a time in parallel.
void FillPoints(const DensityModel& model,
  const std::vector<double> coords[3],
  const double bounds[6],
  const PieceBlock& block,
  double* xyz,
  float* rho)
{
  const int* ext = block.Extent;
  const vtkIdType* np = block.Points;
  vtkSMPTools::For(0,
    np[2],
    [&](vtkIdType kBegin, vtkIdType kEnd)
    {
      for (vtkIdType lk = kBegin; lk < kEnd; ++lk)
      {
        const double z = coords[2][ext[4] + lk];
        for (vtkIdType lj = 0; lj < np[1]; ++lj)
        {
          const double y = coords[1][ext[2] + lj];
          vtkIdType id = np[0] * (lj + np[1] * lk);
          for (vtkIdType li = 0; li < np[0]; ++li, ++id)
          {
            const double x = coords[0][ext[0] + li];
            xyz[3 * id] = x;
            xyz[3 * id + 1] = y;
            xyz[3 * id + 2] = z;
            // The density is a function of the stored coordinates only.
            const double u[3] = { (x - bounds[0]) / (bounds[1] - bounds[0]),
              (y - bounds[2]) / (bounds[3] - bounds[2]),
              (z - bounds[4]) / (bounds[5] - bounds[4]) };
            rho[id] = static_cast<float>(std::log10(model.Evaluate(u)));
          }
        }
      }
    });
}

// The 6 tetrahedra of every hexahedron of the block (offsets and connectivity of a
// vtkCellArray, without the final offset), one k-layer at a time in parallel.
//
// Kuhn split: one tetrahedron per axis permutation (a, b, c), walking from corner (0,0,0)
// along e_a, then e_b, then e_c to (1,1,1). Odd permutations swap the middle two corners so
// that every tetrahedron has positive volume.
template<class Id>
void FillTetrahedra(const PieceBlock& block, Id* offs, Id* conn)
{
  static const int perms[6][3] = {
    { 0, 1, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 0, 2, 1 }, { 2, 1, 0 }, { 1, 0, 2 }
  };
  const vtkIdType* nh = block.Hexes;
  const vtkIdType* np = block.Points;
  const vtkIdType stride[3] = { 1, np[0], np[0] * np[1] };
  vtkIdType tetOffsets[6][4];
  for (int t = 0; t < 6; ++t)
  {
    const vtkIdType a = stride[perms[t][0]];
    const vtkIdType ab = a + stride[perms[t][1]];
    const vtkIdType abc = stride[0] + stride[1] + stride[2];
    const bool odd = t >= 3;
    tetOffsets[t][0] = 0;
    tetOffsets[t][1] = odd ? ab : a;
    tetOffsets[t][2] = odd ? a : ab;
    tetOffsets[t][3] = abc;
  }

  vtkSMPTools::For(0,
    nh[2],
    [&](vtkIdType kBegin, vtkIdType kEnd)
    {
      for (vtkIdType lk = kBegin; lk < kEnd; ++lk)
      {
        for (vtkIdType lj = 0; lj < nh[1]; ++lj)
        {
          vtkIdType hex = nh[0] * (lj + nh[1] * lk);
          vtkIdType base = np[0] * (lj + np[1] * lk);
          for (vtkIdType li = 0; li < nh[0]; ++li, ++hex, ++base)
          {
            vtkIdType cell = 6 * hex;
            for (int t = 0; t < 6; ++t, ++cell)
            {
              offs[cell] = static_cast<Id>(4 * cell);
              Id* c = conn + 4 * cell;
              c[0] = static_cast<Id>(base + tetOffsets[t][0]);
              c[1] = static_cast<Id>(base + tetOffsets[t][1]);
              c[2] = static_cast<Id>(base + tetOffsets[t][2]);
              c[3] = static_cast<Id>(base + tetOffsets[t][3]);
            }
          }
        }
      }
    });
}
} // namespace

//------------------------------------------------------------------------------
vtkEnzoLikeSource::vtkEnzoLikeSource()
{
  this->SetNumberOfInputPorts(0);
}

//------------------------------------------------------------------------------
vtkEnzoLikeSource::~vtkEnzoLikeSource() = default;

//------------------------------------------------------------------------------
void vtkEnzoLikeSource::GetGridResolution(int res[3])
{
  const long n = std::lround(std::cbrt(static_cast<double>(this->NumberOfCells) / 6.0));
  res[0] = res[1] = res[2] = static_cast<int>(std::max(1L, n));
}

//------------------------------------------------------------------------------
vtkIdType vtkEnzoLikeSource::GetActualNumberOfCells()
{
  int res[3];
  this->GetGridResolution(res);
  return 6 * static_cast<vtkIdType>(res[0]) * res[1] * res[2];
}

//------------------------------------------------------------------------------
void vtkEnzoLikeSource::GetPieceExtent(int piece, int numPieces, int extent[6])
{
  int res[3];
  this->GetGridResolution(res);
  vtkEnzoLikeSource::ComputePieceExtent(res, piece, numPieces, extent);
}

//------------------------------------------------------------------------------
void vtkEnzoLikeSource::ComputePieceExtent(const int res[3],
  int piece,
  int numPieces,
  int extent[6])
{
  std::fill(extent, extent + 6, 0);
  if (numPieces < 1 || piece < 0 || piece >= numPieces)
  {
    return;
  }
  int lo[3] = { 0, 0, 0 };
  int hi[3] = { std::max(0, res[0]), std::max(0, res[1]), std::max(0, res[2]) };
  int n = numPieces;
  int p = piece;
  while (n > 1)
  {
    int axis = 0;
    for (int d = 1; d < 3; ++d)
    {
      if (hi[d] - lo[d] > hi[axis] - lo[axis])
      {
        axis = d;
      }
    }
    const std::int64_t len = hi[axis] - lo[axis];
    const int nLeft = n / 2;
    // Cut at the fraction nLeft / n of the extent (rounded), keeping both sides non-empty when
    // the extent allows it.
    std::int64_t cut = (2 * len * nLeft + n) / (2 * static_cast<std::int64_t>(n));
    if (len >= 2)
    {
      cut = std::min(std::max(cut, std::int64_t(1)), len - 1);
    }
    const int cutIndex = lo[axis] + static_cast<int>(cut);
    if (p < nLeft)
    {
      hi[axis] = cutIndex;
      n = nLeft;
    }
    else
    {
      lo[axis] = cutIndex;
      p -= nLeft;
      n -= nLeft;
    }
  }
  for (int d = 0; d < 3; ++d)
  {
    extent[2 * d] = lo[d];
    extent[2 * d + 1] = hi[d];
  }
}

//------------------------------------------------------------------------------
int vtkEnzoLikeSource::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  outInfo->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkEnzoLikeSource::RequestData(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outInfo);
  if (!output)
  {
    vtkErrorMacro("No output vtkUnstructuredGrid.");
    return 0;
  }
  output->Initialize();

  for (int d = 0; d < 3; ++d)
  {
    const double b0 = this->Bounds[2 * d];
    const double b1 = this->Bounds[2 * d + 1];
    if (!std::isfinite(b0) || !std::isfinite(b1) || !(b1 > b0))
    {
      vtkErrorMacro("Invalid Bounds along axis " << d << ": [" << b0 << ", " << b1 << "].");
      return 0;
    }
  }

  int piece = 0;
  int numPieces = 1;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()))
  {
    piece = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER());
  }
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES()))
  {
    numPieces = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  }

  int res[3];
  this->GetGridResolution(res);
  PieceBlock block;
  vtkEnzoLikeSource::ComputePieceExtent(res, piece, numPieces, block.Extent);
  for (int d = 0; d < 3; ++d)
  {
    block.Hexes[d] = block.Extent[2 * d + 1] - block.Extent[2 * d];
    block.Points[d] = block.Hexes[d] + 1;
  }
  const vtkIdType numHexes = block.Hexes[0] * block.Hexes[1] * block.Hexes[2];
  const vtkIdType numPoints =
    numHexes > 0 ? block.Points[0] * block.Points[1] * block.Points[2] : 0;
  const vtkIdType numTets = 6 * numHexes;

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(numPoints);
  vtkNew<vtkFloatArray> density;
  density->SetName("density");
  density->SetNumberOfComponents(1);
  density->SetNumberOfTuples(numPoints);
  // 32-bit ids when they fit (half the connectivity's memory: 160 MB at 10M tetrahedra).
  const bool narrow = 4 * numTets < VTK_INT_MAX && numPoints < VTK_INT_MAX;
  vtkSmartPointer<vtkDataArray> offsets, connectivity;
  if (narrow)
  {
    offsets = vtkSmartPointer<vtkTypeInt32Array>::New();
    connectivity = vtkSmartPointer<vtkTypeInt32Array>::New();
  }
  else
  {
    offsets = vtkSmartPointer<vtkTypeInt64Array>::New();
    connectivity = vtkSmartPointer<vtkTypeInt64Array>::New();
  }
  offsets->SetNumberOfTuples(numTets + 1);
  connectivity->SetNumberOfTuples(4 * numTets);

  if (numHexes > 0)
  {
    const DensityModel model(this->Seed, this->NumberOfHalos, this->NumberOfFilaments);
    std::vector<double> coords[3];
    GridCoordinates(model, res, this->Bounds, this->WidthRatio, coords);
    FillPoints(model,
      coords,
      this->Bounds,
      block,
      vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0),
      density->GetPointer(0));
    if (narrow)
    {
      FillTetrahedra(block,
        vtkTypeInt32Array::FastDownCast(offsets)->GetPointer(0),
        vtkTypeInt32Array::FastDownCast(connectivity)->GetPointer(0));
    }
    else
    {
      FillTetrahedra(block,
        vtkTypeInt64Array::FastDownCast(offsets)->GetPointer(0),
        vtkTypeInt64Array::FastDownCast(connectivity)->GetPointer(0));
    }
  }
  offsets->SetComponent(numTets, 0, static_cast<double>(4 * numTets));

  vtkNew<vtkCellArray> cells;
  if (narrow)
  {
    cells->SetData(
      vtkTypeInt32Array::FastDownCast(offsets), vtkTypeInt32Array::FastDownCast(connectivity));
  }
  else
  {
    cells->SetData(
      vtkTypeInt64Array::FastDownCast(offsets), vtkTypeInt64Array::FastDownCast(connectivity));
  }
  output->SetPoints(points);
  output->SetCells(VTK_TETRA, cells);
  output->GetPointData()->SetScalars(density);
  return 1;
}

//------------------------------------------------------------------------------
void vtkEnzoLikeSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  int res[3];
  this->GetGridResolution(res);
  os << indent << "NumberOfCells: " << this->NumberOfCells << "\n";
  os << indent << "GridResolution: " << res[0] << " x " << res[1] << " x " << res[2] << " ("
     << this->GetActualNumberOfCells() << " tetrahedra)\n";
  os << indent << "Bounds: (" << this->Bounds[0] << ", " << this->Bounds[1] << ", "
     << this->Bounds[2] << ", " << this->Bounds[3] << ", " << this->Bounds[4] << ", "
     << this->Bounds[5] << ")\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "NumberOfHalos: " << this->NumberOfHalos << "\n";
  os << indent << "NumberOfFilaments: " << this->NumberOfFilaments << "\n";
  os << indent << "WidthRatio: " << this->WidthRatio << "\n";
}
