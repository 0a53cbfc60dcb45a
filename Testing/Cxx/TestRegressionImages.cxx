// Regression images of the Enzo-like scene (baselines in Data/Baseline): the three camera
// presets of hybrid-render and the camera inside the mesh. Tolerance: max channel
// difference 2/255 (sampling is deterministic and the image is the same with any thread
// count; the slack covers floating-point differences between compilers and CPUs).
#include "HvrCameraPresets.h"
#include "HvrTransferFunctionPresets.h"
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkEnzoLikeSource.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <iostream>

int TestRegressionImages(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  vtkNew<vtkEnzoLikeSource> src;
  src->SetNumberOfCells(100000);
  src->Update();
  vtkUnstructuredGrid* grid = src->GetOutput();
  double range[2], bounds[6];
  grid->GetPointData()->GetScalars()->GetRange(range);
  grid->GetBounds(bounds);

  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  hvr::ApplyOpacityPreset("dense", range, color, opacity);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(0.02);
  vtkNew<vtkHybridUnstructuredVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetSamplesPerRay(400);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(vol);
  ren->SetBackground(0.1, 0.1, 0.15);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(240, 200);
  win->AddRenderer(ren);

  for (const char* preset : { "zoom-out", "mid-zoom", "zoom-in" })
  {
    hvr::ApplyCameraPreset(preset, bounds, ren->GetActiveCamera());
    ren->ResetCameraClippingRange();
    win->Render();
    check(hvrtest::CompareWithBaseline(win, args, std::string("HybridEnzo-") + preset, 2),
      std::string("baseline ") + preset);
  }
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(0.45, 0.5, 0.55);
  cam->SetFocalPoint(0.2, 0.3, 0.1);
  cam->SetViewUp(0, 1, 0);
  cam->SetViewAngle(50);
  cam->SetClippingRange(0.01, 5);
  win->Render();
  check(hvrtest::CompareWithBaseline(win, args, "HybridEnzo-inside", 2), "baseline inside");
  return check.Result();
}
