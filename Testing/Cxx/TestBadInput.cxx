// Bad input gets a clear error or warning, never a crash or an out-of-bounds read (the
// suite is also run under AddressSanitizer, see docs/TESTING.md); what can still be rendered
// is rendered.
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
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

#include <cmath>
#include <iostream>
#include <limits>

namespace
{
struct Scene
{
  vtkNew<vtkHybridUnstructuredVolumeMapper> Mapper;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> Window;
  vtkNew<hvrtest::MessageCounter> Messages;
  vtkNew<vtkFloatArray> Image;
  Scene()
  {
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(0, 1, 1, 1);
    color->AddRGBPoint(1, 1, 1, 1);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0, 1);
    opacity->AddPoint(1, 1);
    vtkNew<vtkVolumeProperty> prop;
    prop->SetColor(color);
    prop->SetScalarOpacity(opacity);
    prop->SetScalarOpacityUnitDistance(0.1);
    this->Mapper->SetSamplesPerRay(100);
    this->Mapper->AddObserver(vtkCommand::ErrorEvent, this->Messages);
    this->Mapper->AddObserver(vtkCommand::WarningEvent, this->Messages);
    this->Volume->SetMapper(this->Mapper);
    this->Volume->SetProperty(prop);
    this->Renderer->AddVolume(this->Volume);
    this->Window->SetOffScreenRendering(1);
    this->Window->SetSize(40, 40);
    this->Window->AddRenderer(this->Renderer);
    vtkCamera* cam = this->Renderer->GetActiveCamera();
    cam->SetPosition(0.3, 0.3, 4);
    cam->SetFocalPoint(0.3, 0.3, 0);
    cam->SetViewUp(0, 1, 0);
    cam->SetClippingRange(0.1, 10);
  }
  // Renders; returns the summed opacity of the mapper's image (0 if none).
  double Render(vtkUnstructuredGrid* grid)
  {
    this->Messages->Reset();
    this->Mapper->SetInputData(grid);
    this->Window->Render();
    this->Image->Initialize();
    this->Mapper->GetLastImage(this->Image);
    double sum = 0;
    for (vtkIdType i = 0; i < this->Image->GetNumberOfTuples(); ++i)
    {
      sum += this->Image->GetComponent(i, 3);
    }
    return sum;
  }
};

// Tets over points laid out on a line of unit tets along x; scalars 0.5.
vtkSmartPointer<vtkUnstructuredGrid> Tets(int n)
{
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  for (int i = 0; i < n; ++i)
  {
    const double x = 0.7 * i;
    pts->InsertNextPoint(x, 0, 0);
    pts->InsertNextPoint(x + 0.6, 0, 0);
    pts->InsertNextPoint(x, 0.6, 0);
    pts->InsertNextPoint(x, 0, 0.6);
    for (int k = 0; k < 4; ++k)
    {
      s->InsertNextValue(0.5f);
    }
  }
  g->SetPoints(pts);
  g->GetPointData()->SetScalars(s);
  for (int i = 0; i < n; ++i)
  {
    const vtkIdType ids[4] = { 4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3 };
    g->InsertNextCell(VTK_TETRA, 4, ids);
  }
  return g;
}
} // namespace

int TestBadInput(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  Scene scene;

  {
    auto g = Tets(1);
    const double lit = scene.Render(g);
    check(lit > 0 && scene.Messages->Errors == 0 && scene.Messages->Warnings == 0,
      "a valid tet renders without messages");
  }
  {
    // Ghost cells (a piece's copies of its neighbours' cells, vtkGhostType): left out, as
    // their owners draw them; a duplicate drawn twice would double its opacity.
    auto g = Tets(2);
    const double once = scene.Render(g);
    const vtkIdType again[4] = { 0, 1, 2, 3 };
    g->InsertNextCell(VTK_TETRA, 4, again); // tet 0 once more, flagged a ghost
    vtkNew<vtkUnsignedCharArray> ghosts;
    ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
    ghosts->SetNumberOfValues(3);
    ghosts->SetValue(0, 0);
    ghosts->SetValue(1, 0);
    ghosts->SetValue(2, vtkDataSetAttributes::DUPLICATECELL);
    g->GetCellData()->AddArray(ghosts);
    const double lit = scene.Render(g);
    check(std::fabs(lit - once) <= 1e-6 * once && scene.Messages->Warnings == 0,
      "a ghost cell is not drawn (" + std::to_string(lit) + " vs " + std::to_string(once) + ")");
  }
  {
    auto g = Tets(1);
    g->GetPointData()->SetScalars(nullptr);
    g->GetPointData()->RemoveArray("s");
    scene.Render(g);
    check(scene.Messages->Errors == 1, "no scalars: one error (" + scene.Messages->Last + ")");
  }
  {
    auto g = Tets(3);
    auto* s = vtkFloatArray::SafeDownCast(g->GetPointData()->GetScalars());
    s->SetValue(5, std::numeric_limits<float>::quiet_NaN()); // tet 1
    s->SetValue(10, std::numeric_limits<float>::infinity()); // tet 2 (tet 0 stays finite)
    const double lit = scene.Render(g);
    check(scene.Messages->Warnings == 1 && scene.Messages->Errors == 0,
      "NaN/Inf scalars: one warning (" + scene.Messages->Last + ")");
    check(lit > 0, "NaN/Inf scalars: the finite cell is still rendered");
  }
  {
    auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkPoints> pts;
    g->SetPoints(pts);
    vtkNew<vtkFloatArray> s;
    g->GetPointData()->SetScalars(s);
    const double lit = scene.Render(g);
    check(lit == 0 && scene.Messages->Errors == 0, "empty grid: nothing drawn, no error");
  }
  {
    auto g = Tets(2);
    g->GetPoints()->SetPoint(7, 0.35, 0.3, 0); // tet 1 flat: all four points at z = 0
    const double lit = scene.Render(g);
    check(
      scene.Messages->Warnings == 1, "zero-volume tet: one warning (" + scene.Messages->Last + ")");
    check(lit > 0, "zero-volume tet: the other cell is rendered");
  }
  {
    auto g = Tets(2);
    const vtkIdType bad[4] = { 0, 1, 2, 1000 };
    g->InsertNextCell(VTK_TETRA, 4, bad);
    const vtkIdType neg[4] = { 0, -5, 2, 3 };
    g->InsertNextCell(VTK_TETRA, 4, neg);
    const double lit = scene.Render(g);
    check(scene.Messages->Warnings == 1,
      "point ids out of range: one warning (" + scene.Messages->Last + ")");
    check(lit > 0, "point ids out of range: the valid cells are rendered");
  }
  {
    auto g = Tets(2);
    const vtkIdType tri[3] = { 0, 1, 2 };
    g->InsertNextCell(VTK_TRIANGLE, 3, tri);
    g->InsertNextCell(VTK_TRIANGLE, 3, tri);
    const vtkIdType vert[1] = { 3 };
    g->InsertNextCell(VTK_VERTEX, 1, vert);
    const double lit = scene.Render(g);
    check(scene.Messages->Warnings == 1, "0D-2D cells: one warning (" + scene.Messages->Last + ")");
    check(lit > 0, "0D-2D cells: the tets are rendered");
    scene.Messages->Reset();
    scene.Window->Render();
    check(scene.Messages->Warnings == 0, "0D-2D cells: the warning is not repeated every frame");
  }
  {
    auto g = Tets(2);
    const vtkIdType quad[10] = { 0, 1, 2, 3, 4, 5, 6, 7, 0, 1 };
    g->InsertNextCell(VTK_QUADRATIC_TETRA, 10, quad);
    const vtkIdType few[3] = { 0, 1, 2 };
    g->InsertNextCell(VTK_TETRA, 3, few);
    const double lit = scene.Render(g);
    check(scene.Messages->Warnings == 2,
      "unsupported 3D type and wrong point count: warnings (" + scene.Messages->Last + ")");
    check(lit > 0, "unsupported cells: the tets are rendered");
  }
  {
    auto g = Tets(1);
    vtkNew<vtkDoubleArray> v;
    v->SetNumberOfComponents(3);
    v->SetNumberOfTuples(4);
    v->Fill(0.5);
    v->SetName("v");
    g->GetPointData()->SetScalars(v);
    scene.Render(g);
    check(scene.Messages->Errors == 1,
      "3-component scalars, VectorMode DISABLED: one error (" + scene.Messages->Last + ")");
    scene.Mapper->SetVectorModeToComponent();
    scene.Mapper->SetVectorComponent(3);
    scene.Render(g);
    check(
      scene.Messages->Errors == 1 && scene.Messages->Last.find("Component 3") != std::string::npos,
      "component 3 of a 3-component array: one error (" + scene.Messages->Last + ")");
    scene.Mapper->SetVectorComponent(2);
    const double lit = scene.Render(g);
    check(lit > 0 && scene.Messages->Errors == 0, "component 2 of it renders");
    scene.Mapper->SetVectorModeToMagnitude();
    const double litMagnitude = scene.Render(g);
    check(litMagnitude > 0 && scene.Messages->Errors == 0, "its magnitude renders");
    scene.Mapper->SetVectorModeToDisabled();
  }
  {
    auto g = Tets(1);
    g->GetPointData()->SetScalars(nullptr);
    vtkNew<vtkFloatArray> cs;
    cs->SetName("c");
    cs->InsertNextValue(0.5f);
    g->GetCellData()->SetScalars(cs);
    scene.Mapper->SetScalarModeToUseCellData();
    const double lit = scene.Render(g);
    check(lit > 0 && scene.Messages->Errors == 0, "cell scalars render");
    scene.Mapper->SetScalarModeToDefault();
  }
  {
    auto g = Tets(1);
    scene.Renderer->SetViewport(0.5, 0.5, 0.5, 0.5);
    scene.Render(g);
    check(scene.Messages->Warnings == 1 && scene.Messages->Errors == 0,
      "zero-size viewport: one warning (" + scene.Messages->Last + ")");
    scene.Renderer->SetViewport(0, 0, 1, 1);
  }
  {
    auto g = Tets(1);
    vtkCamera* cam = scene.Renderer->GetActiveCamera();
    cam->SetPosition(0.3, 0.3, 4);
    cam->SetFocalPoint(0.3, 0.3, 4);
    scene.Render(g);
    check(scene.Messages->Errors >= 1 || scene.Messages->Warnings >= 1,
      "degenerate camera: reported (" + scene.Messages->Last + ")");
  }
  return check.Result();
}
