// Interactive renders: a render is interactive when the render window's desired update rate
// reaches the mapper's InteractiveUpdateRate (VTK's interactor sets 15 while the user drags);
// it then takes InteractiveSamplesPerRay and an image sample distance chosen to reach the
// frame time, and the next still render is full quality again. A reduced image covers the
// same view, also through the camera's window centre, and is drawn over the whole viewport.
//
// Tolerances. A ray of the reduced image (distance 2) passes through the corner shared by a
// 2 x 2 block of full-resolution pixels; on this smooth field it differs from the block's
// average by little: measured mean 0.0003, max 0.014 (premultiplied RGBA in [0, 1]), checked
// at mean 0.001. The same comparison against the picture of a camera without the window
// centre (what a reduction that ignored it would give) measured mean 0.17, checked > 0.004.
// The window, stretched bilinearly, against the full-resolution window: measured mean
// 0.25/255 per channel, checked at 1/255 (drawn unstretched, over a quarter of the viewport,
// the picture would be off by far more). With an opaque sphere: see SPHERE_TOLERANCE.
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkEnzoLikeSource.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

namespace
{
// Reduced rays against the full ones with an opaque sphere in the mesh: measured mean 0.0008
// (the sphere's silhouette, where a ray and its block disagree, adds to the 0.0003 without
// it); the same reduced image against the full one without the sphere measured 0.0100.
const double SPHERE_TOLERANCE = 0.002;
// Mean absolute difference between a reduced image (w x h, distance 2) and the 2 x 2 block
// averages of a full one (2w x 2h); -1 if the sizes do not fit.
double BlockDifference(vtkFloatArray* reduced, int w, int h, vtkFloatArray* full, double* worst)
{
  if (reduced->GetNumberOfTuples() != w * h || full->GetNumberOfTuples() != 4 * w * h)
  {
    return -1;
  }
  double sum = 0;
  *worst = 0;
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      for (int c = 0; c < 4; ++c)
      {
        double avg = 0;
        for (int k = 0; k < 4; ++k)
        {
          const int fx = 2 * x + (k & 1), fy = 2 * y + (k >> 1);
          avg += 0.25 * full->GetComponent(fy * 2 * w + fx, c);
        }
        const double d = std::fabs(reduced->GetComponent(y * w + x, c) - avg);
        sum += d;
        *worst = std::max(*worst, d);
      }
    }
  }
  return sum / (4.0 * w * h);
}

double MeanDifference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b)
{
  if (a.size() != b.size() || a.empty())
  {
    return 1e9;
  }
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i)
  {
    sum += std::abs(int(a[i]) - int(b[i]));
  }
  return sum / a.size();
}

std::string Value(const std::string& json, const std::string& key)
{
  const size_t at = json.find("\"" + key + "\": ");
  if (at == std::string::npos)
  {
    return "";
  }
  const size_t b = at + key.size() + 4;
  return json.substr(b, json.find_first_of(",\n", b) - b);
}
}

int TestInteractiveRendering(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  vtkNew<vtkEnzoLikeSource> src;
  src->SetNumberOfCells(20000);
  src->Update();
  double range[2];
  src->GetOutput()->GetPointData()->GetScalars()->GetRange(range);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0, 0, 1);
  color->AddRGBPoint(range[1], 1, 1, 0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.01);
  opacity->AddPoint(range[1], 0.8);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(0.05);
  vtkNew<vtkHybridUnstructuredVolumeMapper> mapper;
  mapper->SetInputConnection(src->GetOutputPort());
  mapper->SetSamplesPerRay(256);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(vol);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(200, 150);
  win->AddRenderer(ren);
  ren->ResetCamera();
  vtkCamera* cam = ren->GetActiveCamera();
  cam->Zoom(1.6);
  cam->SetWindowCenter(0.3, -0.2);

  // 1. A still render (the window's default rate, 0.0001): full resolution and samples.
  vtkNew<vtkFloatArray> full, reduced;
  win->Render();
  mapper->GetLastImage(full);
  std::string st = mapper->GetLastFrameStatistics();
  check(!mapper->GetLastFrameInteractive() && full->GetNumberOfTuples() == 200 * 150,
    "a still render is full resolution (" + std::to_string(full->GetNumberOfTuples()) + " pixels)");
  check(Value(st, "samples_per_ray") == "256", "and takes all the samples");

  // 2. Interactive (the rate VTK's interactor sets while dragging): the interactive samples
  // and, with a frame time no frame can reach, the coarsest image.
  win->SetDesiredUpdateRate(15);
  mapper->SetInteractiveFrameTime(1e-9);
  win->Render();
  mapper->GetLastImage(reduced);
  st = mapper->GetLastFrameStatistics();
  check(mapper->GetLastFrameInteractive(), "a render at 15 frames a second is interactive");
  check(mapper->GetLastImageSampleDistance() == 8 && reduced->GetNumberOfTuples() == 25 * 19,
    "at the coarsest distance, 8: 25 x 19 rays (" + std::to_string(reduced->GetNumberOfTuples()) +
      ")");
  check(Value(st, "samples_per_ray") == "32",
    "with samples per ray following the distance: 256 / 8 = 32 (at most the interactive 128)");
  check(std::string(mapper->GetLastFrameSummary()).find("interactive") != std::string::npos,
    "the summary line says interactive");
  // A frame time every frame reaches: full resolution again.
  mapper->SetInteractiveFrameTime(1000);
  win->Render();
  check(mapper->GetLastImageSampleDistance() == 1, "a generous frame time: distance 1");
  // Without the adjustment: the still distance, the interactive samples.
  mapper->AutoAdjustSampleDistancesOff();
  mapper->SetImageSampleDistance(2);
  win->Render();
  check(mapper->GetLastImageSampleDistance() == 2 && mapper->GetLastFrameInteractive(),
    "AutoAdjustSampleDistances off: ImageSampleDistance");
  mapper->SetImageSampleDistance(1);
  mapper->AutoAdjustSampleDistancesOn();

  // 3. Still again: full quality.
  win->SetDesiredUpdateRate(0.0001);
  win->Render();
  check(!mapper->GetLastFrameInteractive() && mapper->GetLastImageSampleDistance() == 1,
    "the next still render is full quality");
  int w = 0, h = 0;
  const std::vector<unsigned char> fullWindow = hvrtest::GrabRGB(win, w, h);

  // 4. A reduced image is the same view as the full one, through the window centre.
  mapper->SetImageSampleDistance(2);
  win->Render();
  mapper->GetLastImage(reduced);
  double worst = 0;
  const double same = BlockDifference(reduced, 100, 75, full, &worst);
  std::cout << "distance 2 against the full image's 2 x 2 averages: mean " << same << ", max "
            << worst << "\n";
  check(same >= 0 && same < 0.001, "the reduced image is the full one's view (mean < 0.001)");
  const std::vector<unsigned char> reducedWindow = hvrtest::GrabRGB(win, w, h);
  const double drawn = MeanDifference(reducedWindow, fullWindow);
  std::cout << "window at distance 2 against the full window: mean " << drawn << "/255\n";
  check(drawn < 1, "drawn stretched over the whole viewport (mean < 1/255)");
  // The control: a camera without the window centre gives another picture.
  cam->SetWindowCenter(0, 0);
  mapper->SetImageSampleDistance(1);
  win->Render();
  mapper->GetLastImage(full);
  const double other = BlockDifference(reduced, 100, 75, full, &worst);
  std::cout << "against the picture without the window centre: mean " << other << "\n";
  check(other > 0.004, "which differs from the picture without the window centre");

  // 5. Opaque geometry stops the reduced rays where it stops the full ones: each ray takes
  // the z-buffer's depth under its centre.
  double b[6];
  src->GetOutput()->GetBounds(b);
  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
  sphere->SetRadius(0.2 * (b[1] - b[0]));
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> sm;
  sm->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(sm);
  ren->AddActor(actor);
  win->Render();
  vtkNew<vtkFloatArray> fullSphere;
  mapper->GetLastImage(fullSphere);
  mapper->SetImageSampleDistance(2);
  win->Render();
  mapper->GetLastImage(reduced);
  const double withSphere = BlockDifference(reduced, 100, 75, fullSphere, &worst);
  const double withoutSphere = BlockDifference(reduced, 100, 75, full, &worst);
  std::cout << "with an opaque sphere, distance 2 against the full image: mean " << withSphere
            << "; against the full image without the sphere: mean " << withoutSphere << "\n";
  check(withSphere >= 0 && withSphere < SPHERE_TOLERANCE,
    "the reduced rays stop at the sphere as the full ones do");
  check(withoutSphere > 2.5 * SPHERE_TOLERANCE, "and the sphere does stop them");
  return check.Result();
}
