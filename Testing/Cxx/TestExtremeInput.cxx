// The mapper at the edges of its input (issue 17, sections 1 and 4): a mesh of every supported
// cell type with polyhedra and quadratic cells among them (left out with one warning, the
// rest the picture of the block), a transfer function with two coincident points (a step),
// double scalars beyond float's range (1e300: left out with one warning) and point ids beyond
// 2^31 (left out with one warning). Each picture is checked against Beer-Lambert for the
// block, in both integration modes.
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace
{
std::string Num(double v)
{
  char b[32];
  std::snprintf(b, sizeof(b), "%.3g", v);
  return b;
}

// The block [-1/2, 1/2]^2 x [0, 1] moved by (kDX, kDY) so that no pixel's ray lies in a cell's
// face plane (TestExtremes.cxx), seen along -z in parallel projection on 32 x 32 pixels.
constexpr double kDX = 0.013, kDY = 0.007;
constexpr int kSize = 32;

struct Scene
{
  vtkNew<vtkHybridUnstructuredVolumeMapper> Mapper;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkVolumeProperty> Property;
  vtkNew<vtkColorTransferFunction> Color;
  vtkNew<vtkPiecewiseFunction> Opacity;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> Window;
  vtkNew<hvrtest::MessageCounter> Messages;
  vtkNew<vtkFloatArray> Image;
  Scene()
  {
    this->Color->AddRGBPoint(0, 1, 1, 1);
    this->Color->AddRGBPoint(1, 1, 1, 1);
    this->Property->SetColor(this->Color);
    this->Property->SetScalarOpacity(this->Opacity);
    this->Mapper->SetSamplesPerRay(200);
    this->Mapper->SetEarlyRayTerminationOpacity(1.0);
    this->Mapper->AddObserver(vtkCommand::ErrorEvent, this->Messages);
    this->Mapper->AddObserver(vtkCommand::WarningEvent, this->Messages);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
    this->Window->SetOffScreenRendering(1);
    this->Window->SetSize(kSize, kSize);
    this->Window->AddRenderer(this->Renderer);
    vtkCamera* cam = this->Renderer->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetParallelScale(1.0);
    cam->SetPosition(0, 0, 5);
    cam->SetFocalPoint(0, 0, 0);
    cam->SetViewUp(0, 1, 0);
    cam->SetClippingRange(1, 10);
  }
  // Renders; the worst |A - alpha| over the block's pixels and the largest A elsewhere.
  void Render(vtkUnstructuredGrid* grid, double alpha, double& worst, double& outside)
  {
    this->Messages->Reset();
    this->Mapper->SetInputData(grid);
    this->Window->Render();
    this->Image->Initialize();
    this->Mapper->GetLastImage(this->Image);
    worst = outside = 0;
    if (this->Image->GetNumberOfTuples() != kSize * kSize)
    {
      worst = outside = 1;
      return;
    }
    for (int py = 0; py < kSize; ++py)
    {
      for (int px = 0; px < kSize; ++px)
      {
        const double x = (2.0 * px + 1) / kSize - 1 - kDX, y = (2.0 * py + 1) / kSize - 1 - kDY;
        const double a = this->Image->GetComponent(py * kSize + px, 3);
        if (std::fabs(x) < 0.5 && std::fabs(y) < 0.5)
        {
          worst = std::max(worst, std::fabs(a - alpha));
        }
        else
        {
          outside = std::max(outside, a);
        }
      }
    }
  }
};

// The block of n^3 cubes with point scalars s = z (a linear field: any split into tetrahedra
// interpolates it exactly), each cube of the type k = (i + j + k) % 4: hexahedron, voxel, two
// wedges, five tetrahedra.
vtkSmartPointer<vtkUnstructuredGrid> MixedBlock(int n)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  const int np = n + 1;
  for (int k = 0; k < np; ++k)
  {
    for (int j = 0; j < np; ++j)
    {
      for (int i = 0; i < np; ++i)
      {
        const double z = static_cast<double>(k) / n;
        pts->InsertNextPoint(
          kDX - 0.5 + static_cast<double>(i) / n, kDY - 0.5 + static_cast<double>(j) / n, z);
        s->InsertNextValue(static_cast<float>(z));
      }
    }
  }
  g->SetPoints(pts);
  g->GetPointData()->SetScalars(s);
  auto id = [&](int i, int j, int k) { return static_cast<vtkIdType>((k * np + j) * np + i); };
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        // Corners c[a][b][c] = (i + a, j + b, k + c).
        vtkIdType c[2][2][2];
        for (int a = 0; a < 2; ++a)
        {
          for (int b = 0; b < 2; ++b)
          {
            for (int e = 0; e < 2; ++e)
            {
              c[a][b][e] = id(i + a, j + b, k + e);
            }
          }
        }
        switch ((i + j + k) % 4)
        {
          case 0:
          {
            const vtkIdType h[8] = { c[0][0][0],
              c[1][0][0],
              c[1][1][0],
              c[0][1][0],
              c[0][0][1],
              c[1][0][1],
              c[1][1][1],
              c[0][1][1] };
            g->InsertNextCell(VTK_HEXAHEDRON, 8, h);
            break;
          }
          case 1:
          {
            const vtkIdType v[8] = { c[0][0][0],
              c[1][0][0],
              c[0][1][0],
              c[1][1][0],
              c[0][0][1],
              c[1][0][1],
              c[0][1][1],
              c[1][1][1] };
            g->InsertNextCell(VTK_VOXEL, 8, v);
            break;
          }
          case 2:
          {
            // Split along the plane through the edges (0,0)-(1,1) in x, y: two triangular prisms.
            const vtkIdType w0[6] = {
              c[0][0][0], c[1][0][0], c[1][1][0], c[0][0][1], c[1][0][1], c[1][1][1]
            };
            const vtkIdType w1[6] = {
              c[0][0][0], c[1][1][0], c[0][1][0], c[0][0][1], c[1][1][1], c[0][1][1]
            };
            g->InsertNextCell(VTK_WEDGE, 6, w0);
            g->InsertNextCell(VTK_WEDGE, 6, w1);
            break;
          }
          default:
          {
            // The five-tetrahedron split of a cube: four corners and the middle one.
            const vtkIdType t[5][4] = { { c[0][0][0], c[1][0][0], c[0][1][0], c[0][0][1] },
              { c[1][1][0], c[0][1][0], c[1][0][0], c[1][1][1] },
              { c[1][0][1], c[0][0][1], c[1][1][1], c[1][0][0] },
              { c[0][1][1], c[1][1][1], c[0][0][1], c[0][1][0] },
              { c[1][0][0], c[0][1][0], c[0][0][1], c[1][1][1] } };
            for (const auto& tet : t)
            {
              g->InsertNextCell(VTK_TETRA, 4, tet);
            }
          }
        }
      }
    }
  }
  return g;
}

// Adds, in front of the block (z 1.2 .. 1.6, inside its projection), a polyhedron (a cube), a
// quadratic tetrahedron and a quadratic hexahedron: cells the mapper does not render.
void AddUnsupportedCells(vtkUnstructuredGrid* g)
{
  vtkPoints* pts = g->GetPoints();
  auto* s = vtkFloatArray::SafeDownCast(g->GetPointData()->GetScalars());
  const vtkIdType first = pts->GetNumberOfPoints();
  for (int k = 0; k < 20; ++k)
  {
    // 20 points spread over the box [-0.3, 0.3]^2 x [1.2, 1.6].
    pts->InsertNextPoint(-0.3 + 0.6 * ((k * 7) % 20) / 19.0,
      -0.3 + 0.6 * ((k * 3) % 20) / 19.0,
      1.2 + 0.4 * (k % 5) / 4.0);
    s->InsertNextValue(0.5f);
  }
  std::vector<vtkIdType> ids(20);
  for (int k = 0; k < 20; ++k)
  {
    ids[k] = first + k;
  }
  // The cube of corners 0..7 (ids first + 0..7) as a polyhedron: 6 quads.
  const vtkIdType faces[] = { 4,
    ids[0],
    ids[1],
    ids[2],
    ids[3],
    4,
    ids[4],
    ids[5],
    ids[6],
    ids[7],
    4,
    ids[0],
    ids[1],
    ids[5],
    ids[4],
    4,
    ids[1],
    ids[2],
    ids[6],
    ids[5],
    4,
    ids[2],
    ids[3],
    ids[7],
    ids[6],
    4,
    ids[3],
    ids[0],
    ids[4],
    ids[7] };
  g->InsertNextCell(VTK_POLYHEDRON, 8, ids.data(), 6, faces);
  g->InsertNextCell(VTK_QUADRATIC_TETRA, 10, ids.data());
  g->InsertNextCell(VTK_QUADRATIC_HEXAHEDRON, 20, ids.data());
}
} // namespace

int TestExtremeInput(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  Scene scene;
  const char* modes[2] = { "sampled", "exact" };
  // Tolerances: exact mode 1e-5 (float partials); sampled mode 1e-4 (a constant opacity is
  // exact under sampling; float rounding of 200 samples), 2e-3 with the step (the table of
  // 1024 entries spreads it over 1/1023 of the scalar range: at most 0.5/1023 of optical
  // depth 2 moved, times exp(-1)).
  for (int m = 0; m < 2; ++m)
  {
    scene.Mapper->SetIntegrationMode(m == 0 ? vtkHybridUnstructuredVolumeMapper::SAMPLED
                                            : vtkHybridUnstructuredVolumeMapper::EXACT);
    const std::string mode = modes[m];
    // 1. Every supported type in one block, and the unsupported ones in front of it.
    scene.Opacity->RemoveAllPoints();
    scene.Opacity->AddPoint(0, 0.6);
    scene.Opacity->AddPoint(1, 0.6);
    scene.Property->SetScalarOpacityUnitDistance(0.5);
    const double alpha = -std::expm1(-0.6 / 0.5);
    auto g = MixedBlock(3);
    double worst, outside;
    scene.Render(g, alpha, worst, outside);
    check(worst < (m ? 1e-5 : 1e-4) && outside == 0 && scene.Messages->Warnings == 0 &&
        scene.Messages->Errors == 0,
      mode + ": hexahedra, voxels, wedges and tetrahedra make the block (|A - alpha| " +
        Num(worst) + ", outside " + Num(outside) + ")");
    AddUnsupportedCells(g);
    g->Modified();
    scene.Render(g, alpha, worst, outside);
    check(worst < (m ? 1e-5 : 1e-4) && outside == 0,
      mode + ": polyhedra and quadratic cells are left out (|A - alpha| " + Num(worst) + ")");
    check(scene.Messages->Warnings == 1 && scene.Messages->Errors == 0 &&
        scene.Messages->Last.find("Skipped 3 3D cells of unsupported types") != std::string::npos,
      mode + ": one warning for them (" + scene.Messages->Last + ")");

    // 2. Two coincident opacity points: a step from 0 to 1 at s = 0.5, i.e. half-way through
    // the block (s = z): A = 1 - exp(-0.5 / u).
    scene.Opacity->RemoveAllPoints();
    scene.Opacity->AllowDuplicateScalarsOn();
    scene.Opacity->AddPoint(0, 0);
    scene.Opacity->AddPoint(0.5, 0);
    scene.Opacity->AddPoint(0.5, 1);
    scene.Opacity->AddPoint(1, 1);
    scene.Property->SetScalarOpacityUnitDistance(0.25);
    const double step = -std::expm1(-0.5 / 0.25);
    scene.Render(MixedBlock(3), step, worst, outside);
    check(worst < (m ? 1e-5 : 2e-3) && scene.Messages->Errors == 0,
      mode + ": a step of two coincident points (|A - alpha| " + Num(worst) + ", alpha " +
        Num(step) + ")");
    scene.Opacity->AllowDuplicateScalarsOff();

    // 3. Double scalars of 1e300 and -1e300 (beyond float's range) at two points: the cells
    // that use them are left out with one warning, the others rendered.
    scene.Opacity->RemoveAllPoints();
    scene.Opacity->AddPoint(0, 0.6);
    scene.Opacity->AddPoint(1, 0.6);
    scene.Property->SetScalarOpacityUnitDistance(0.5);
    auto h = MixedBlock(3);
    vtkNew<vtkDoubleArray> ds;
    ds->SetName("d");
    ds->DeepCopy(h->GetPointData()->GetScalars());
    ds->SetValue(21, 1e300);
    ds->SetValue(42, -1e300);
    h->GetPointData()->SetScalars(ds);
    scene.Render(h, alpha, worst, outside);
    check(scene.Messages->Warnings == 1 &&
        scene.Messages->Last.find("beyond float's range") != std::string::npos,
      mode + ": 1e300 scalars, one warning (" + scene.Messages->Last + ")");
    check(worst < 1 && worst > 1e-3 && outside == 0,
      mode + ": 1e300 scalars, their cells left out, the others drawn (|A - alpha| " + Num(worst) +
        ")");

    // 4. Point ids of 2^31 and 2^40 (beyond the points): left out with one warning.
    auto b = MixedBlock(3);
    const vtkIdType big[2][4] = { { 0, 1, 4, vtkIdType(1) << 31 },
      { 0, 1, 4, vtkIdType(1) << 40 } };
    b->InsertNextCell(VTK_TETRA, 4, big[0]);
    b->InsertNextCell(VTK_TETRA, 4, big[1]);
    scene.Render(b, alpha, worst, outside);
    check(scene.Messages->Warnings == 1 &&
        scene.Messages->Last.find("Skipped 2 cells with point ids out of range") !=
          std::string::npos &&
        worst < (m ? 1e-5 : 1e-4),
      mode + ": ids beyond 2^31, one warning (" + scene.Messages->Last + ")");
  }
  return check.Result();
}
