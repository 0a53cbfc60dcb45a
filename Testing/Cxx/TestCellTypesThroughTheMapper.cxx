// The mapper's own split of its input (HvrInputMesh.cxx, hvr::Tetrahedralizer) against exact
// answers that know nothing of it (Testing/Common/HvrCellBlocks.h): vtkUnstructuredGrids of
// VTK_HEXAHEDRON, VTK_VOXEL, VTK_WEDGE, VTK_PYRAMID and VTK_TETRA cells (and a mix), rendered
// offscreen by vtkHybridUnstructuredVolumeMapper in both integration modes, every pixel of the
// mapper's float image (GetLastImage) compared with a closed form along the pixel's ray, the
// ray taken from VTK's own camera (vtkRenderer::DisplayToWorld of the pixel centre at the near
// and far planes).
//   - Cell data: two blocks of different cell values, their cells interleaved in the list,
//     and a ghost-flagged copy of block 2 in front (half vtkDataSetAttributes::DUPLICATECELL,
//     half HIDDENCELL; block 1's cells flagged EXTERIORCELL, which hides nothing): piecewise
//     Beer-Lambert through blocks 1 and 2 only. Without its flags the copy must be drawn (the
//     three-block answer): the copy is where it would change the picture.
//   - A linear point field over one box, meshed in every type: the closed form of a linear
//     ramp along every ray (each split interpolates a linear field exactly), and the same
//     picture in every type.
// The same meshes through the core alone: Testing/Core/TestCellTypes.cxx.
#include "HvrCellBlocks.h"
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataSetAttributes.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace
{
using hvrtest::CellBlock;

const int kTypes[] = { hvrtest::BlockHexahedron,
  hvrtest::BlockVoxel,
  hvrtest::BlockWedge,
  hvrtest::BlockPyramid,
  hvrtest::BlockTetra,
  hvrtest::BlockMixed };

// The cells as a vtkUnstructuredGrid: point scalars "s" from `field`, or cell scalars "c",
// and optionally the cell ghost array.
vtkSmartPointer<vtkUnstructuredGrid> ToGrid(const CellBlock& b,
  const hvrtest::LinearField* field,
  const std::vector<float>* cellValues,
  const std::vector<unsigned char>* ghosts)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  for (int64_t i = 0; i < b.NumberOfPoints(); ++i)
  {
    pts->InsertNextPoint(&b.Points[3 * i]);
    if (field)
    {
      s->InsertNextValue(static_cast<float>(field->At(&b.Points[3 * i])));
    }
  }
  grid->SetPoints(pts);
  grid->Allocate(b.NumberOfCells());
  for (int64_t c = 0; c < b.NumberOfCells(); ++c)
  {
    std::vector<vtkIdType> ids(
      b.Connectivity.begin() + b.Offsets[c], b.Connectivity.begin() + b.Offsets[c + 1]);
    grid->InsertNextCell(b.Types[c], static_cast<vtkIdType>(ids.size()), ids.data());
  }
  if (field)
  {
    grid->GetPointData()->SetScalars(s);
  }
  if (cellValues)
  {
    vtkNew<vtkFloatArray> c;
    c->SetName("c");
    for (float v : *cellValues)
    {
      c->InsertNextValue(v);
    }
    grid->GetCellData()->SetScalars(c);
  }
  if (ghosts)
  {
    vtkNew<vtkUnsignedCharArray> g;
    g->SetName(vtkDataSetAttributes::GhostArrayName());
    for (unsigned char v : *ghosts)
    {
      g->InsertNextValue(v);
    }
    grid->GetCellData()->AddArray(g);
  }
  return grid;
}

// A camera and an image size (the views of TestCellTypes.cxx).
struct Shot
{
  std::string Name;
  bool Parallel;
  double Position[3], FocalPoint[3], ViewUp[3];
  double Scale; // parallel scale or view angle
  double Near, Far;
  int W, H;
  void Apply(vtkCamera* cam) const
  {
    cam->SetPosition(this->Position);
    cam->SetFocalPoint(this->FocalPoint);
    cam->SetViewUp(this->ViewUp);
    cam->SetParallelProjection(this->Parallel);
    if (this->Parallel)
    {
      cam->SetParallelScale(this->Scale);
    }
    else
    {
      cam->SetViewAngle(this->Scale);
    }
    cam->SetClippingRange(this->Near, this->Far);
  }
};

// Orthographic along +z, 48 x 40 pixels 1/32 wide: no pixel centre on an outer face of the
// boxes (at multiples of 1/32), many rays in the cells' inner faces.
Shot Aligned()
{
  return { "aligned", true, { 0, 0, -2 }, { 0, 0, 0 }, { 0, 1, 0 }, 0.625, 0.5, 10, 48, 40 };
}

Shot Oblique(const double f[3])
{
  return {
    "oblique", false, { 1.1, -0.8, -2.3 }, { f[0], f[1], f[2] }, { 0.1, 1, 0 }, 36, 0.5, 20, 48, 40
  };
}

// The eye in the inner face plane x = x0, an odd width: the middle column's rays lie in it.
Shot EyeInAFacePlane(double x0)
{
  return { "eye in a face plane",
    false,
    { x0, 0.1, -2.4 },
    { x0, 0.1, 0.5 },
    { 0, 1, 0 },
    36,
    0.5,
    20,
    47,
    40 };
}

// One window, renderer and mapper, reused by every render.
struct Scene
{
  vtkNew<vtkHybridUnstructuredVolumeMapper> Mapper;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> Window;
  vtkNew<hvrtest::MessageCounter> Messages;
  int W = 0, H = 0;
  Scene()
  {
    this->Mapper->SetEarlyRayTerminationOpacity(1.0); // the whole integral is compared
    this->Mapper->AddObserver(vtkCommand::ErrorEvent, this->Messages);
    this->Mapper->AddObserver(vtkCommand::WarningEvent, this->Messages);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
    this->Window->SetOffScreenRendering(1);
    this->Window->AddRenderer(this->Renderer);
  }

  // Renders `grid` (cell or point scalars) through the linear transfer function; returns the
  // mapper's image (premultiplied RGBA floats, row 0 at the bottom), empty if none.
  std::vector<float> Render(vtkUnstructuredGrid* grid,
    bool cellData,
    const hvrtest::LinearTransferFunction& tf,
    const Shot& shot,
    bool exact,
    int samples)
  {
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(tf.S0, tf.RGB0[0], tf.RGB0[1], tf.RGB0[2]);
    color->AddRGBPoint(tf.S1, tf.RGB1[0], tf.RGB1[1], tf.RGB1[2]);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(tf.S0, tf.A0);
    opacity->AddPoint(tf.S1, tf.A1);
    this->Property->SetColor(color);
    this->Property->SetScalarOpacity(opacity);
    this->Property->SetScalarOpacityUnitDistance(tf.Unit);
    this->Mapper->SetInputData(grid);
    if (cellData)
    {
      this->Mapper->SetScalarModeToUseCellData();
    }
    else
    {
      this->Mapper->SetScalarModeToUsePointData();
    }
    this->Mapper->SetIntegrationMode(exact ? vtkHybridUnstructuredVolumeMapper::EXACT
                                           : vtkHybridUnstructuredVolumeMapper::SAMPLED);
    this->Mapper->SetSamplesPerRay(samples);
    this->W = shot.W;
    this->H = shot.H;
    this->Window->SetSize(shot.W, shot.H);
    shot.Apply(this->Renderer->GetActiveCamera());
    this->Window->Render();
    vtkNew<vtkFloatArray> img;
    this->Mapper->GetLastImage(img);
    if (img->GetNumberOfTuples() != static_cast<vtkIdType>(shot.W) * shot.H)
    {
      return {};
    }
    return std::vector<float>(img->GetPointer(0), img->GetPointer(0) + 4 * shot.W * shot.H);
  }

  // The pixel's ray from VTK's camera: o + t d, t in [0, 1] from the near to the far plane.
  void PixelRay(int px, int py, double o[3], double d[3])
  {
    double p[2][4];
    for (int k = 0; k < 2; ++k)
    {
      this->Renderer->SetDisplayPoint(px + 0.5, py + 0.5, k);
      this->Renderer->DisplayToWorld();
      this->Renderer->GetWorldPoint(p[k]);
    }
    for (int i = 0; i < 3; ++i)
    {
      o[i] = p[0][i] / p[0][3];
      d[i] = p[1][i] / p[1][3] - o[i];
    }
  }

  // World length per unit of view depth along direction d, and the view depth range of the
  // points (the sampled mode's sampling spans the rendered cells').
  double LengthPerDepth(const double d[3])
  {
    double dop[3];
    this->Renderer->GetActiveCamera()->GetDirectionOfProjection(dop);
    return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) /
      (d[0] * dop[0] + d[1] * dop[1] + d[2] * dop[2]);
  }
  double DepthSpan(const std::vector<double>& pts)
  {
    vtkCamera* cam = this->Renderer->GetActiveCamera();
    double dop[3], pos[3];
    cam->GetDirectionOfProjection(dop);
    cam->GetPosition(pos);
    double z0 = 1e300, z1 = -1e300;
    for (size_t p = 0; p < pts.size(); p += 3)
    {
      const double z = (pts[p] - pos[0]) * dop[0] + (pts[p + 1] - pos[1]) * dop[1] +
        (pts[p + 2] - pos[2]) * dop[2];
      z0 = std::min(z0, z);
      z1 = std::max(z1, z);
    }
    return z1 - z0;
  }
};

// ---- Cell data.

const hvrtest::LinearTransferFunction
  kCellTF = { 0.25, 0.75, { 1.0, 0.35, 0.1 }, { 0.1, 0.45, 1.0 }, 0.9, 0.3, 0.5 };

// Block 1 over z in [0, 0.75] (value 0.25), block 2 over [0.75, 1.5] (0.75) shifted by one
// brick in x, and the ghost copy of block 2 over [-0.75, 0]; 2^3 bricks each.
struct Blocks
{
  CellBlock Cells;
  std::vector<float> Values;
  std::vector<unsigned char> Ghosts;
  std::vector<hvrtest::ConstantBox> Drawn, All; // blocks 1 and 2; and the copy
  std::vector<double> DrawnPoints;              // the points of blocks 1 and 2
};

Blocks MakeBlocks(int type)
{
  Blocks s;
  const double lo[3][3] = {
    { -22 / 32.0, -14 / 32.0, 0 }, { -8 / 32.0, -14 / 32.0, 0.75 }, { -8 / 32.0, -14 / 32.0, -0.75 }
  };
  const double hi[3][3] = {
    { 6 / 32.0, 14 / 32.0, 0.75 }, { 20 / 32.0, 14 / 32.0, 1.5 }, { 20 / 32.0, 14 / 32.0, 0 }
  };
  const float values[3] = { 0.25f, 0.75f, 0.75f };
  std::vector<CellBlock> blocks;
  for (int b = 0; b < 3; ++b)
  {
    blocks.push_back(hvrtest::MeshBox(type, 2, lo[b], hi[b]));
    hvrtest::ConstantBox box;
    std::copy(lo[b], lo[b] + 3, box.Lo);
    std::copy(hi[b], hi[b] + 3, box.Hi);
    kCellTF.At(values[b], box.RGB, box.Tau);
    s.All.push_back(box);
    if (b < 2)
    {
      s.Drawn.push_back(box);
      s.DrawnPoints.insert(s.DrawnPoints.end(), blocks[b].Points.begin(), blocks[b].Points.end());
    }
  }
  std::vector<int> blockOf;
  s.Cells = hvrtest::Interleave(blocks, blockOf);
  int copies = 0;
  for (int b : blockOf)
  {
    s.Values.push_back(values[b]);
    s.Ghosts.push_back(b == 0 ? vtkDataSetAttributes::EXTERIORCELL
        : b == 1
        ? 0
        : (copies++ % 2 ? vtkDataSetAttributes::HIDDENCELL : vtkDataSetAttributes::DUPLICATECELL));
  }
  return s;
}

// Worst |pixel - piecewise Beer-Lambert| over the image as a fraction of the pixel's
// tolerance: floor, plus in sampled mode with `slack` one sample's optical depth per box
// crossed (the sample count in a box misses its length by less than one sample of world
// length dz l, dz = depth span / S, l the length per depth; that bounds the change of alpha
// and of each colour channel, colours <= 1). Counts the pixels that cross each box.
double CompareBoxes(Scene& scene,
  const std::vector<float>& img,
  const std::vector<hvrtest::ConstantBox>& boxes,
  double floor,
  double dz,
  std::vector<int>& crossing)
{
  if (img.empty())
  {
    return 1e300;
  }
  double worst = 0;
  crossing.assign(boxes.size() + 1, 0); // per box, and the pixels crossing two or more
  std::vector<double> lengths;
  for (int py = 0; py < scene.H; ++py)
  {
    for (int px = 0; px < scene.W; ++px)
    {
      double o[3], d[3], want[4];
      scene.PixelRay(px, py, o, d);
      hvrtest::ConstantBoxesPixel(o, d, 0, 1, boxes, want, &lengths);
      double tol = floor;
      int crossed = 0;
      for (size_t b = 0; b < boxes.size(); ++b)
      {
        if (lengths[b] > 0)
        {
          tol += dz * scene.LengthPerDepth(d) * boxes[b].Tau;
          ++crossing[b];
          ++crossed;
        }
      }
      crossing.back() += crossed > 1;
      for (int c = 0; c < 4; ++c)
      {
        worst = std::max(worst, std::fabs(img[4 * (py * scene.W + px) + c] - want[c]) / tol);
      }
    }
  }
  return worst;
}

// ---- A linear point field.

const double kLo[3] = { -18 / 32.0, -18 / 32.0, 0 }, kHi[3] = { 18 / 32.0, 18 / 32.0, 36 / 32.0 };
const hvrtest::LinearField kField = { 0.5, { 0.25, -0.375, 0.3125 } };

hvrtest::LinearTransferFunction FieldTF()
{
  const double smin = kField(kLo[0], kHi[1], kLo[2]), smax = kField(kHi[0], kLo[1], kHi[2]);
  return { smin, smax, { 0.9, 0.2, 0.1 }, { 0.1, 0.6, 0.9 }, 0.1, 0.9, 0.5 };
}

// Worst |pixel - closed form| over the image; the brightest closed-form opacity.
double CompareLinear(Scene& scene, const std::vector<float>& img, double& maxAlpha)
{
  if (img.empty())
  {
    return 1e300;
  }
  const hvrtest::LinearTransferFunction tf = FieldTF();
  double worst = 0;
  maxAlpha = 0;
  for (int py = 0; py < scene.H; ++py)
  {
    for (int px = 0; px < scene.W; ++px)
    {
      double o[3], d[3], want[4];
      scene.PixelRay(px, py, o, d);
      hvrtest::LinearBoxPixel(o, d, 0, 1, kLo, kHi, kField, tf, want);
      maxAlpha = std::max(maxAlpha, want[3]);
      for (int c = 0; c < 4; ++c)
      {
        worst = std::max(worst, std::fabs(img[4 * (py * scene.W + px) + c] - want[c]));
      }
    }
  }
  return worst;
}

double MaxDifference(const std::vector<float>& a, const std::vector<float>& b)
{
  double d = a.size() == b.size() && !a.empty() ? 0 : 1e300;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
  {
    d = std::max(d, static_cast<double>(std::fabs(a[i] - b[i])));
  }
  return d;
}

std::string Format(const char* fmt, double v)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}
} // namespace

// Tolerances (premultiplied float image, per channel of every pixel): exact mode 2e-6 (float
// segment depths and scalars, as in the core test Testing/Core/TestCellTypes.cxx; measured
// here at most 3.1e-7 against Beer-Lambert and 3.0e-7 against the linear closed form);
// sampled mode in the aligned view 2e-6: with S = 240 every ray's box lengths are whole
// numbers of samples (the blocks meet at the middle of the sampling, and at a third and two
// thirds with the unflagged copy drawn), so the sum is Beer-Lambert (measured 1.1e-7); for the
// linear field at S = 256 the midpoint rule's O(dz^2) error, 3.5e-7 by the core's convergence
// measurements (measured 4.3e-7 with the float rounding); sampled mode in the oblique view
// 2e-6 plus one sample's optical depth per block crossed (measured at most 0.85 of that).
int TestCellTypesThroughTheMapper(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  Scene scene;
  const double cellFocal[3] = { -0.05, 0, 0.75 };

  for (int type : kTypes)
  {
    const std::string name = hvrtest::BlockCellName(type);
    const Blocks s = MakeBlocks(type);
    auto grid = ToGrid(s.Cells, nullptr, &s.Values, &s.Ghosts);
    std::vector<int> crossing;
    for (bool exact : { true, false })
    {
      const std::string mode = exact ? "exact" : "sampled";
      scene.Messages->Reset();
      const std::vector<float> img = scene.Render(grid, true, kCellTF, Aligned(), exact, 240);
      const double worst = CompareBoxes(scene, img, s.Drawn, 2e-6, 0, crossing);
      check(worst <= 1 && scene.Messages->Errors + scene.Messages->Warnings == 0,
        "cell values follow every split tetrahedron, ghost copy not drawn: " + name +
          ", aligned, " + mode + Format(" (worst %.3f of 2e-6)", worst));
      check(crossing[0] > 300 && crossing[1] > 300 && crossing[2] > 100,
        name + ": rays cross block 1 (" + std::to_string(crossing[0]) + "), block 2 (" +
          std::to_string(crossing[1]) + ") and both (" + std::to_string(crossing[2]) + ")");
    }
    if (type == hvrtest::BlockHexahedron || type == hvrtest::BlockMixed)
    {
      const Shot oblique = Oblique(cellFocal);
      const std::vector<float> img = scene.Render(grid, true, kCellTF, oblique, true, 64);
      double worst = CompareBoxes(scene, img, s.Drawn, 2e-6, 0, crossing);
      check(worst <= 1 && crossing[2] > 100,
        "cell values follow every split tetrahedron: " + name + ", oblique, exact" +
          Format(" (worst %.3f of 2e-6)", worst));
      const int S = 1000;
      const std::vector<float> sampled = scene.Render(grid, true, kCellTF, oblique, false, S);
      worst =
        CompareBoxes(scene, sampled, s.Drawn, 2e-6, scene.DepthSpan(s.DrawnPoints) / S, crossing);
      check(worst <= 1,
        "cell values follow every split tetrahedron: " + name + ", oblique, sampled" +
          Format(" (worst %.3f of 2e-6 + one sample per block)", worst));
    }
  }
  {
    // The control: without its ghost flags the copy is drawn, in front of block 1.
    const Blocks s = MakeBlocks(hvrtest::BlockHexahedron);
    auto grid = ToGrid(s.Cells, nullptr, &s.Values, nullptr);
    std::vector<int> crossing;
    for (bool exact : { true, false })
    {
      const std::vector<float> img = scene.Render(grid, true, kCellTF, Aligned(), exact, 240);
      const double worst = CompareBoxes(scene, img, s.All, 2e-6, 0, crossing);
      const double without = CompareBoxes(scene, img, s.Drawn, 2e-6, 0, crossing);
      check(worst <= 1 && without > 1e4,
        std::string("without its ghost flags the copy is drawn (three blocks), ") +
          (exact ? "exact" : "sampled") + Format(": worst %.3f of 2e-6", worst) +
          Format(", %.0f times it against two blocks", without));
    }
  }

  const double focal[3] = { -0.05, -0.03, 0.56 };
  const hvrtest::LinearTransferFunction tf = FieldTF();
  std::vector<float> hexImage;
  for (int type : kTypes)
  {
    const std::string name = hvrtest::BlockCellName(type);
    const CellBlock b = hvrtest::MeshBox(type, 3, kLo, kHi);
    auto grid = ToGrid(b, &kField, nullptr, nullptr);
    for (const Shot& shot : { Aligned(), Oblique(focal), EyeInAFacePlane(6 / 32.0) })
    {
      scene.Messages->Reset();
      const std::vector<float> img = scene.Render(grid, false, tf, shot, true, 64);
      double maxAlpha;
      const double worst = CompareLinear(scene, img, maxAlpha);
      check(
        worst <= 2e-6 && maxAlpha > 0.6 && scene.Messages->Errors + scene.Messages->Warnings == 0,
        "linear point field is exact in every split: " + name + ", " + shot.Name + ", exact mode" +
          Format(" within %.2e of the closed form", worst));
      if (shot.Name == std::string("oblique"))
      {
        if (type == hvrtest::BlockHexahedron)
        {
          hexImage = img;
        }
        else
        {
          const double d = MaxDifference(img, hexImage);
          check(d <= 2e-6, name + " draw the picture of hexahedra" + Format(" (within %.2e)", d));
        }
      }
    }
    const std::vector<float> sampled = scene.Render(grid, false, tf, Aligned(), false, 256);
    double maxAlpha;
    const double worst = CompareLinear(scene, sampled, maxAlpha);
    check(worst <= 2e-6,
      "linear point field: " + name + ", aligned, sampled mode (S = 256)" +
        Format(" within %.2e of the closed form", worst));
  }
  return check.Result();
}
