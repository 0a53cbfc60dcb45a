// Threads: the picture does not depend on the number of threads (each pixel is composited
// by one thread in a fixed order, so the images are bitwise equal), the mapper uses a
// parallel vtkSMPTools backend when VTK's default is Sequential, and it keeps a backend the
// user chose (run with --expect-backend NAME under VTK_SMP_BACKEND_IN_USE=NAME).
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkEnzoLikeSource.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <iostream>
#include <string>

int TestThreads(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  const std::string expected =
    args.Has("--expect-backend") ? args.Value("--expect-backend") : std::string("STDThread");
  vtkNew<vtkEnzoLikeSource> src;
  src->SetNumberOfCells(50000);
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
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(vol);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(128, 96);
  win->AddRenderer(ren);
  ren->ResetCamera();

  vtkNew<vtkFloatArray> one, two;
  mapper->SetNumberOfThreads(1);
  win->Render();
  mapper->GetLastImage(one);
  const std::string s1 = mapper->GetLastFrameStatistics();
  mapper->SetNumberOfThreads(2);
  win->Render();
  mapper->GetLastImage(two);
  const std::string s2 = mapper->GetLastFrameStatistics();
  std::cout << s2;

  bool same = one->GetNumberOfTuples() == two->GetNumberOfTuples() && one->GetNumberOfTuples() > 0;
  double lit = 0;
  for (vtkIdType i = 0; same && i < 4 * one->GetNumberOfTuples(); ++i)
  {
    same = one->GetValue(i) == two->GetValue(i);
    lit += one->GetValue(i);
  }
  check(same, "1 and 2 threads give bitwise-identical images");
  check(lit > 0, "the image is not empty");
  check(s2.find("\"smp_backend\": \"" + expected + "\"") != std::string::npos,
    "backend is " + expected);
  if (expected != "Sequential")
  {
    check(s2.find("\"threads\": 2") != std::string::npos, "2 threads used");
    check(s1.find("\"threads\": 1") != std::string::npos, "1 thread used");
  }
  return check.Result();
}
