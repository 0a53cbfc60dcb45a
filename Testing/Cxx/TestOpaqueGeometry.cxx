// Opaque geometry inside the volume: rays stop at the z-buffer depth, and the volume is
// blended over the geometry and the background. Block of constant opacity with an opaque
// sphere at its centre, orthographic view along z: over the sphere the volume's opacity is
// 1 - exp(-a d / u) with d the distance from the block's front face to the sphere's front,
// elsewhere it spans the whole block. Tolerance 2e-3: the ray ends at the last sample in
// front of the surface (S = 2000 over a depth of 1, so within 5e-4 in length) and the
// depth buffer is 24 bits; the window colour is checked within 3/255 (8-bit framebuffer).
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <iostream>

int TestOpaqueGeometry(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  const double lo[3] = { -1, -1, -0.5 }, hi[3] = { 1, 1, 0.5 };
  auto grid = hvrtest::HexGrid(5, lo, hi, [](double, double, double) { return 0.5; });
  const double a = 0.5, u = 0.5;
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 0.2, 0.4, 1.0);
  color->AddRGBPoint(1, 0.2, 0.4, 1.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, a);
  opacity->AddPoint(1, a);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(u);
  vtkNew<vtkHybridUnstructuredVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetSamplesPerRay(2000);
  mapper->SetEarlyRayTerminationOpacity(1.0);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);

  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(0.3);
  sphere->SetThetaResolution(64);
  sphere->SetPhiResolution(64);
  vtkNew<vtkPolyDataMapper> sm;
  sm->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(sm);
  actor->GetProperty()->SetColor(1, 0, 0);
  actor->GetProperty()->SetAmbient(1.0);
  actor->GetProperty()->SetDiffuse(0.0);
  actor->GetProperty()->SetSpecular(0.0);

  vtkNew<vtkRenderer> ren;
  ren->AddActor(actor);
  ren->AddVolume(vol);
  ren->SetBackground(0, 0, 0);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(100, 100);
  win->AddRenderer(ren);
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(0, 0, 3);
  cam->SetFocalPoint(0, 0, 0);
  cam->SetViewUp(0, 1, 0);
  cam->ParallelProjectionOn();
  cam->SetParallelScale(1.2);
  cam->SetClippingRange(1, 5);
  win->Render();

  vtkNew<vtkFloatArray> img;
  mapper->GetLastImage(img);
  int w = 0, h = 0;
  const auto rgb = hvrtest::GrabRGB(win, w, h);
  if (!check(img->GetNumberOfTuples() == 100 * 100 && w == 100 && h == 100, "image sizes"))
  {
    return 1;
  }
  // Pixel (50, 50): centre at NDC (0.01, 0.01) * 1.2 -> world (0.012, 0.012).
  auto worldX = [](int p) { return ((2.0 * p + 1.0) / 100 - 1.0) * 1.2; };
  const double x = worldX(50), y = worldX(50);
  const double zs = std::sqrt(0.09 - x * x - y * y); // sphere front at z = +zs (camera at +z)
  const double dFront = 0.5 - zs;
  const double expectOver = 1 - std::exp(-a / u * dFront);
  const float* p = img->GetPointer(4 * (50 * 100 + 50));
  std::cout << "over the sphere: alpha " << p[3] << ", expected " << expectOver << "\n";
  check(std::fabs(p[3] - expectOver) < 2e-3, "rays stop at the opaque surface");
  // A pixel beside the sphere sees the full block thickness.
  const float* q = img->GetPointer(4 * (50 * 100 + 10));
  const double expectFull = 1 - std::exp(-a / u * 1.0);
  std::cout << "beside the sphere: alpha " << q[3] << ", expected " << expectFull << "\n";
  check(std::fabs(q[3] - expectFull) < 2e-3, "full thickness elsewhere");
  // Window colour over the sphere: volume premultiplied colour + (1 - alpha) * red.
  const unsigned char* c = &rgb[3 * (50 * 100 + 50)];
  const double er = (0.2 * expectOver + (1 - expectOver) * 1.0) * 255;
  const double eg = 0.4 * expectOver * 255, eb = 1.0 * expectOver * 255;
  std::cout << "window pixel " << int(c[0]) << " " << int(c[1]) << " " << int(c[2]) << ", expected "
            << er << " " << eg << " " << eb << "\n";
  check(std::fabs(c[0] - er) <= 3 && std::fabs(c[1] - eg) <= 3 && std::fabs(c[2] - eb) <= 3,
    "blended over the opaque geometry");
  return check.Result();
}
