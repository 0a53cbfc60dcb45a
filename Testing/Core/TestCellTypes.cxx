// Split cells through the whole frame, against exact answers (HvrCellBlocks.h) that know
// nothing of the split: boxes meshed as hexahedra, voxels, wedges, pyramids, tetrahedra and a
// mix of them, split by hvr::Tetrahedralizer the way the mapper splits its input
// (HvrInputMesh.cxx: point scalars of the centre points appended, a cell's value repeated for
// each tetrahedron it became), and rendered by hvr::RenderFrame in both integration modes.
//   - Cell data: two blocks of different values, their cells interleaved in the list, must
//     give piecewise Beer-Lambert in every pixel (each ray crosses block 1 over L1 with one
//     attenuation and colour, block 2 over L2 with the other).
//   - A linear point field is interpolated exactly by every split (a centre point's mean of
//     the corners is the field there), so one box meshed in every type must give the closed
//     form of a linear ramp along each ray, and the same picture in every type.
// The mapper's side of the split (cell scalars following it, ghost cells left out) is tested
// through VTK in Testing/Cxx/TestCellTypesThroughTheMapper.cxx.
#include "HvrCellBlocks.h"
#include "HvrFrame.h"
#include "HvrTestUtil.h"
#include "HvrTetrahedralize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace
{
using hvrtest::CellBlock;

const int kTypes[] = { hvrtest::BlockHexahedron,
  hvrtest::BlockVoxel,
  hvrtest::BlockWedge,
  hvrtest::BlockPyramid,
  hvrtest::BlockTetra,
  hvrtest::BlockMixed };

int TetsPerCell(int type)
{
  switch (type)
  {
    case hvr::Tetra:
      return 1;
    case hvr::Pyramid:
      return 2;
    case hvr::Wedge:
      return 3;
    default:
      return 12; // hexahedra and voxels, around a centre point
  }
}

// The cells split as the mapper splits them: point scalars from `field` (the centre points'
// from the Tetrahedralizer), or with `cellValues` one value per cell, repeated for each of
// its tetrahedra.
hvrtest::OwnedMesh Split(const CellBlock& b,
  const hvrtest::LinearField* field,
  const std::vector<float>* cellValues)
{
  hvrtest::OwnedMesh m;
  m.Points = b.Points;
  const int64_t npts = b.NumberOfPoints();
  std::vector<float> pointValues;
  for (int64_t i = 0; field && i < npts; ++i)
  {
    pointValues.push_back(static_cast<float>(field->At(&b.Points[3 * i])));
  }
  hvr::Tetrahedralizer split(m.Points.data(), npts, field ? pointValues.data() : nullptr);
  for (int64_t c = 0; c < b.NumberOfCells(); ++c)
  {
    const int made = split.Split(b.Types[c], &b.Connectivity[b.Offsets[c]], m.Tets);
    EXPECT_EQ(made, TetsPerCell(b.Types[c])) << "cell " << c << " of type " << b.Types[c];
    if (cellValues)
    {
      m.Scalars.insert(m.Scalars.end(), made, (*cellValues)[c]);
    }
  }
  m.Points.insert(m.Points.end(), split.ExtraPoints.begin(), split.ExtraPoints.end());
  if (field)
  {
    m.Scalars = pointValues;
    m.Scalars.insert(m.Scalars.end(), split.ExtraScalars.begin(), split.ExtraScalars.end());
  }
  m.CellScalars = cellValues != nullptr;
  return m;
}

// The pixel's ray p(z) = O + z D, z the view depth (HvrView.h: right = dir x up, pixel
// centres at ndc = 2 (p + 0.5) / size - 1), from the camera alone.
struct Ray
{
  double O[3], D[3];
};

Ray PixelRay(const hvr::Camera& cam, int w, int h, int px, int py)
{
  double dir[3], right[3], up[3];
  auto normalize = [](double a[3])
  {
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    a[0] /= n;
    a[1] /= n;
    a[2] /= n;
  };
  auto cross = [](const double a[3], const double b[3], double c[3])
  {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  };
  for (int i = 0; i < 3; ++i)
  {
    dir[i] = cam.FocalPoint[i] - cam.Position[i];
  }
  normalize(dir);
  cross(dir, cam.ViewUp, right);
  normalize(right);
  cross(right, dir, up);
  const double sy =
    cam.Parallel ? cam.ParallelScale : std::tan(cam.ViewAngle * 3.14159265358979323846 / 360);
  const double sx = sy * w / h;
  const double nx = (2.0 * px + 1) / w - 1, ny = (2.0 * py + 1) / h - 1;
  Ray r;
  for (int i = 0; i < 3; ++i)
  {
    const double side = nx * sx * right[i] + ny * sy * up[i];
    r.O[i] = cam.Position[i] + (cam.Parallel ? side : 0.0);
    r.D[i] = dir[i] + (cam.Parallel ? 0.0 : side);
  }
  return r;
}

// View depth range of the points (the sampled mode's sampling spans the visible cells').
void DepthRange(const hvr::Camera& cam, const std::vector<double>& pts, double& z0, double& z1)
{
  double dir[3], n = 0;
  for (int i = 0; i < 3; ++i)
  {
    dir[i] = cam.FocalPoint[i] - cam.Position[i];
    n += dir[i] * dir[i];
  }
  z0 = 1e300;
  z1 = -1e300;
  for (size_t p = 0; p < pts.size(); p += 3)
  {
    double z = 0;
    for (int i = 0; i < 3; ++i)
    {
      z += (pts[p + i] - cam.Position[i]) * dir[i];
    }
    z /= std::sqrt(n);
    z0 = std::min(z0, z);
    z1 = std::max(z1, z);
  }
}

// A transfer function linear between (s0, rgb0, a0) and (s1, rgb1, a1), as a table of 64
// entries (interpolating a line, the table is the line; the exact mode's breakpoints are its
// entries).
hvr::TransferFunction LinearTF(const hvrtest::LinearTransferFunction& f)
{
  const int n = 64;
  std::vector<float> rgb, op;
  for (int i = 0; i < n; ++i)
  {
    const double t = i / double(n - 1);
    for (int c = 0; c < 3; ++c)
    {
      rgb.push_back(static_cast<float>(f.RGB0[c] + t * (f.RGB1[c] - f.RGB0[c])));
    }
    op.push_back(static_cast<float>(f.A0 + t * (f.A1 - f.A0)));
  }
  hvr::TransferFunction tf;
  EXPECT_TRUE(tf.Set(f.S0, f.S1, rgb, op, f.Unit));
  return tf;
}

hvr::SamplerOptions Options(hvr::Integration mode, int samples)
{
  hvr::SamplerOptions o;
  o.Integration = mode;
  o.SamplesPerRay = samples;
  o.TerminationOpacity = 2.f; // no early termination: the whole integral is compared
  o.TileSize = 16;
  return o;
}

// A camera and an image size.
struct Shot
{
  const char* Name;
  hvr::Camera Cam;
  int W, H;
};

// Orthographic along +z, 48 x 40 pixels 1/32 wide: pixel centres at odd multiples of 1/64,
// so no ray runs along an outer face of the boxes below (at multiples of 1/32), while many
// run in the cells' inner faces (the diagonal planes of square bricks), and every ray crosses
// the faces z = const at right angles.
Shot Aligned()
{
  Shot s{ "aligned", hvr::Camera(), 48, 40 };
  s.Cam.Position[2] = -2;
  s.Cam.FocalPoint[2] = 0;
  s.Cam.Parallel = true;
  s.Cam.ParallelScale = 0.625; // 40 pixels of 1/32
  s.Cam.Near = 0.5;
  s.Cam.Far = 10;
  return s;
}

// Perspective, from off every axis: rays enter and leave through every face at slants.
Shot Oblique(const double focal[3])
{
  Shot s{ "oblique", hvr::Camera(), 48, 40 };
  const double pos[3] = { 1.1, -0.8, -2.3 };
  std::copy(pos, pos + 3, s.Cam.Position);
  std::copy(focal, focal + 3, s.Cam.FocalPoint);
  s.Cam.ViewUp[0] = 0.1;
  s.Cam.ViewAngle = 36;
  s.Cam.Near = 0.5;
  s.Cam.Far = 20;
  return s;
}

// Perspective with the eye in the plane x = x0 (an inner face plane of the box below),
// looking along +z: with an odd width the middle column's rays lie in that plane.
Shot EyeInAFacePlane(double x0)
{
  Shot s{ "eye in a face plane", hvr::Camera(), 47, 40 };
  const double pos[3] = { x0, 0.1, -2.4 }, focal[3] = { x0, 0.1, 0.5 };
  std::copy(pos, pos + 3, s.Cam.Position);
  std::copy(focal, focal + 3, s.Cam.FocalPoint);
  s.Cam.ViewAngle = 36;
  s.Cam.Near = 0.5;
  s.Cam.Far = 20;
  return s;
}

// ---- Cell data: two blocks.

// Block 1 over z in [0, 0.75], block 2 over [0.75, 1.5], shifted by one brick in x so that
// rays cross block 1 alone, both, or block 2 alone; 2^3 bricks each, conforming where they
// touch. Values 0.25 and 0.75.
struct TwoBlocks
{
  std::vector<hvrtest::ConstantBox> Boxes;
  CellBlock Cells;
  std::vector<float> Values; // per cell
};

const hvrtest::LinearTransferFunction
  kCellTF = { 0.25, 0.75, { 1.0, 0.35, 0.1 }, { 0.1, 0.45, 1.0 }, 0.9, 0.3, 0.5 };

TwoBlocks MakeTwoBlocks(int type)
{
  TwoBlocks s;
  const double lo1[3] = { -22 / 32.0, -14 / 32.0, 0 }, hi1[3] = { 6 / 32.0, 14 / 32.0, 0.75 };
  const double lo2[3] = { -8 / 32.0, -14 / 32.0, 0.75 }, hi2[3] = { 20 / 32.0, 14 / 32.0, 1.5 };
  std::vector<int> blockOf;
  s.Cells = hvrtest::Interleave(
    { hvrtest::MeshBox(type, 2, lo1, hi1), hvrtest::MeshBox(type, 2, lo2, hi2) }, blockOf);
  const float values[2] = { 0.25f, 0.75f };
  for (int b : blockOf)
  {
    s.Values.push_back(values[b]);
  }
  for (int b = 0; b < 2; ++b)
  {
    hvrtest::ConstantBox box;
    std::copy(b ? lo2 : lo1, (b ? lo2 : lo1) + 3, box.Lo);
    std::copy(b ? hi2 : hi1, (b ? hi2 : hi1) + 3, box.Hi);
    kCellTF.At(values[b], box.RGB, box.Tau);
    s.Boxes.push_back(box);
  }
  return s;
}

struct CellDataResult
{
  double Worst = 0; // max over pixels and channels of |pixel - expected| / tolerance
  int Only[2] = { 0, 0 }, Both = 0;
  int Failed = 0; // pixel channels beyond the tolerance
};

// Renders the two blocks and compares every pixel with piecewise Beer-Lambert, within
// floor + per-block slack (sampled mode: dz |D| tau of each block crossed, see below).
CellDataResult CheckTwoBlocks(const TwoBlocks& s,
  const Shot& shot,
  hvr::Integration mode,
  int samples,
  double floor,
  bool slack)
{
  const hvrtest::OwnedMesh mesh = Split(s.Cells, nullptr, &s.Values);
  const hvr::Camera& cam = shot.Cam;
  const int w = shot.W, h = shot.H;
  hvr::View view;
  EXPECT_TRUE(view.Set(cam, w, h));
  hvr::FrameResult res;
  EXPECT_TRUE(hvr::RenderFrame(
    mesh.View(), view, LinearTF(kCellTF), Options(mode, samples), hvr::ThreadFor(2), res))
    << res.Error;
  double z0, z1;
  DepthRange(cam, mesh.Points, z0, z1);
  const double dz = (z1 - z0) / samples;
  CellDataResult out;
  std::vector<double> lengths;
  for (int py = 0; py < h; ++py)
  {
    for (int px = 0; px < w; ++px)
    {
      const Ray r = PixelRay(cam, w, h, px, py);
      double want[4];
      hvrtest::ConstantBoxesPixel(r.O, r.D, cam.Near, cam.Far, s.Boxes, want, &lengths);
      // The sampled mode counts whole samples of world length dz |D| in each block: the
      // count misses the block's length by less than one sample, so its optical depth by
      // less than dz |D| tau, which bounds the change of alpha and of every colour channel
      // (colours <= 1).
      double tol = floor;
      for (int b = 0; b < 2; ++b)
      {
        if (lengths[b] > 0 && slack)
        {
          tol +=
            dz * std::sqrt(r.D[0] * r.D[0] + r.D[1] * r.D[1] + r.D[2] * r.D[2]) * s.Boxes[b].Tau;
        }
      }
      out.Only[0] += lengths[0] > 0 && lengths[1] == 0;
      out.Only[1] += lengths[1] > 0 && lengths[0] == 0;
      out.Both += lengths[0] > 0 && lengths[1] > 0;
      for (int c = 0; c < 4; ++c)
      {
        const double d = std::fabs(res.RGBA[4 * (py * w + px) + c] - want[c]);
        out.Worst = std::max(out.Worst, d / tol);
        // The first failing pixel of the scene is shown, the others counted.
        EXPECT_TRUE(d <= tol || ++out.Failed > 1)
          << shot.Name << ", pixel " << px << "," << py << " channel " << c << ": "
          << res.RGBA[4 * (py * w + px) + c] << " expected " << want[c] << " (lengths "
          << lengths[0] << ", " << lengths[1] << ")";
      }
    }
  }
  EXPECT_EQ(out.Failed, 0) << shot.Name << ": pixel channels beyond the tolerance";
  return out;
}
} // namespace

// Every cell type, the cells of the two blocks interleaved in the list (a value taken from
// the neighbouring cell is the other block's), in both modes. Tolerances: exact mode 2e-6
// (float segment depths, ~2.4e-7 at depth ~3, times tau <= 1.8, the float partials and
// image; measured at most 3.2e-7); sampled mode in the aligned view 2e-6: the sampling spans
// [2, 3.5] and the blocks meet at its middle, so with S even each block holds exactly its
// share of samples and the sum is Beer-Lambert up to the float rounding of S factors
// (measured 8e-8); sampled mode in the oblique view 2e-6 plus one sample's optical depth per
// block crossed (CheckTwoBlocks; measured at most 0.85 of that).
TEST(CellTypes, CellValuesFollowEverySplitTetrahedron)
{
  const double focal[3] = { -0.05, 0, 0.75 };
  for (int type : kTypes)
  {
    const TwoBlocks s = MakeTwoBlocks(type);
    const std::string name = hvrtest::BlockCellName(type);
    const CellDataResult aligned =
      CheckTwoBlocks(s, Aligned(), hvr::Integration::Exact, 64, 2e-6, false);
    EXPECT_GT(aligned.Only[0], 100) << name;
    EXPECT_GT(aligned.Only[1], 100) << name;
    EXPECT_GT(aligned.Both, 100) << name;
    const CellDataResult sampled =
      CheckTwoBlocks(s, Aligned(), hvr::Integration::Sampled, 200, 2e-6, false);
    const CellDataResult oblique =
      CheckTwoBlocks(s, Oblique(focal), hvr::Integration::Exact, 64, 2e-6, false);
    EXPECT_GT(oblique.Both, 100) << name;
    const CellDataResult obliqueSampled =
      CheckTwoBlocks(s, Oblique(focal), hvr::Integration::Sampled, 1000, 2e-6, true);
    std::printf("cell data, %s: worst/tolerance exact %.3f, sampled %.3f; oblique exact %.3f, "
                "sampled %.3f\n",
      name.c_str(),
      aligned.Worst,
      sampled.Worst,
      oblique.Worst,
      obliqueSampled.Worst);
  }
}

namespace
{
// ---- A linear point field: one box.

// The box [-18, 18] x [-18, 18] x [0, 36] / 32 in 3^3 bricks of 12 / 32 (coordinates and the
// field's values at the points and the bricks' centres are dyadic, exact in float).
const double kLo[3] = { -18 / 32.0, -18 / 32.0, 0 }, kHi[3] = { 18 / 32.0, 18 / 32.0, 36 / 32.0 };
const hvrtest::LinearField kField = { 0.5, { 0.25, -0.375, 0.3125 } };

// Over the field's range on the box: opacity 0.1 -> 0.9 per 0.5 (tau 0.2 -> 1.8).
hvrtest::LinearTransferFunction FieldTF()
{
  const double smin = kField(kLo[0], kHi[1], kLo[2]), smax = kField(kHi[0], kLo[1], kHi[2]);
  return { smin, smax, { 0.9, 0.2, 0.1 }, { 0.1, 0.6, 0.9 }, 0.1, 0.9, 0.5 };
}

struct FieldResult
{
  double Worst = 0;    // max |pixel - closed form|
  double MaxAlpha = 0; // of the closed form
  int Covered = 0;
  std::vector<float> Image;
};

FieldResult CheckLinearField(int type, const Shot& shot, hvr::Integration mode, int samples)
{
  const hvrtest::OwnedMesh mesh = Split(hvrtest::MeshBox(type, 3, kLo, kHi), &kField, nullptr);
  const hvrtest::LinearTransferFunction f = FieldTF();
  const hvr::Camera& cam = shot.Cam;
  const int w = shot.W, h = shot.H;
  hvr::View view;
  EXPECT_TRUE(view.Set(cam, w, h));
  hvr::FrameResult res;
  EXPECT_TRUE(hvr::RenderFrame(
    mesh.View(), view, LinearTF(f), Options(mode, samples), hvr::ThreadFor(2), res))
    << res.Error;
  FieldResult out;
  out.Image = res.RGBA;
  for (int py = 0; py < h; ++py)
  {
    for (int px = 0; px < w; ++px)
    {
      const Ray r = PixelRay(cam, w, h, px, py);
      double want[4];
      hvrtest::LinearBoxPixel(r.O, r.D, cam.Near, cam.Far, kLo, kHi, kField, f, want);
      out.Covered += want[3] > 0;
      out.MaxAlpha = std::max(out.MaxAlpha, want[3]);
      for (int c = 0; c < 4; ++c)
      {
        out.Worst = std::max(out.Worst, std::fabs(res.RGBA[4 * (py * w + px) + c] - want[c]));
      }
    }
  }
  return out;
}

double MaxDifference(const std::vector<float>& a, const std::vector<float>& b)
{
  double d = a.size() == b.size() ? 0 : 1e300;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
  {
    d = std::max(d, static_cast<double>(std::fabs(a[i] - b[i])));
  }
  return d;
}
} // namespace

// Every cell type in three views: aligned (rays along the diagonal faces of the square
// bricks), oblique, and with the eye in an inner face plane (the middle column's rays lie in
// it). Tolerances: exact mode 2e-6 against the closed form (float depths and scalars, as
// Exact.LinearRampThroughOneTetMatchesItsClosedForm; measured at most 3.0e-7); sampled mode in
// the aligned view, where every ray spans the whole sampling, 2e-6 at S = 256: the samples'
// attenuations sum the linear tau exactly (the midpoint rule), the colour of each step is off
// by O(dz^3), so the picture by O(dz^2): measured 2.27e-5, 5.67e-6, 1.43e-6 at S = 32, 64,
// 128 (a quarter per doubling), 4.0e-7 at 256 (3.5e-7 by the trend, plus float rounding).
TEST(CellTypes, LinearPointFieldIsExactInEverySplit)
{
  const double focal[3] = { -0.05, -0.03, 0.56 };
  for (int type : kTypes)
  {
    const std::string name = hvrtest::BlockCellName(type);
    for (const Shot& shot : { Aligned(), Oblique(focal), EyeInAFacePlane(6 / 32.0) })
    {
      const FieldResult exact = CheckLinearField(type, shot, hvr::Integration::Exact, 64);
      EXPECT_GT(exact.Covered, 400) << name;
      EXPECT_GT(exact.MaxAlpha, 0.6) << name;
      EXPECT_LT(exact.Worst, 2e-6) << name << ", " << shot.Name;
      std::printf("linear field, %s, %s: exact mode vs closed form %.2e (max opacity %.3f)\n",
        name.c_str(),
        shot.Name,
        exact.Worst,
        exact.MaxAlpha);
    }
    const FieldResult sampled = CheckLinearField(type, Aligned(), hvr::Integration::Sampled, 256);
    EXPECT_LT(sampled.Worst, 2e-6) << name;
    std::printf("linear field, %s, aligned: sampled mode (S = 256) vs closed form %.2e\n",
      name.c_str(),
      sampled.Worst);
  }
}

// Every split of the same box and field is the same piecewise-linear function, so the exact
// mode draws the same picture whatever the cell type (within float rounding of the segment
// depths, which differ with the cells' faces: 2e-6; measured at most 1.2e-7).
TEST(CellTypes, EveryCellTypeDrawsTheSamePicture)
{
  const double focal[3] = { -0.05, -0.03, 0.56 };
  const Shot shot = Oblique(focal);
  const FieldResult hex =
    CheckLinearField(hvrtest::BlockHexahedron, shot, hvr::Integration::Exact, 64);
  for (int type : kTypes)
  {
    const FieldResult other = CheckLinearField(type, shot, hvr::Integration::Exact, 64);
    const double d = MaxDifference(hex.Image, other.Image);
    EXPECT_LT(d, 2e-6) << hvrtest::BlockCellName(type) << " vs hexahedra";
    std::printf("%s vs hexahedra: %.2e\n", hvrtest::BlockCellName(type).c_str(), d);
  }
}
