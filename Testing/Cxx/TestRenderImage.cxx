// RenderImage (no OpenGL, no window) makes the frame Render() draws: the same scene rendered
// both ways gives the same floats, bit for bit (they are one frame of the core on the same
// view: the camera's projection for the viewport's aspect), and the window's pixels are
// those floats composed over the background as the CLI composes them (within 1/255: the
// OpenGL blend's rounding). RenderImage also works on a renderer that has no window at all,
// follows the requested image size (not a window's), honours an abort from the renderer's
// window, and refuses what Render() refuses.
#include "HvrCameraPresets.h"
#include "HvrTransferFunctionPresets.h"
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCallbackCommand.h"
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

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <thread>
#include <vector>

namespace
{
std::vector<float> LastImage(vtkHybridUnstructuredVolumeMapper* m)
{
  vtkNew<vtkFloatArray> a;
  m->GetLastImage(a);
  return std::vector<float>(a->GetPointer(0), a->GetPointer(0) + 4 * a->GetNumberOfTuples());
}

void AbortAtOnce(vtkObject* window, unsigned long, void*, void*)
{
  static_cast<vtkRenderWindow*>(window)->SetAbortRender(1);
}
} // namespace

int TestRenderImage(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  vtkNew<vtkEnzoLikeSource> src;
  src->SetNumberOfCells(20000);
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
  mapper->SetSamplesPerRay(128);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  const double bg[3] = { 0.2, 0.3, 0.4 };
  const int W = 120, H = 90;

  // Render() through an OpenGL window.
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(vol);
  ren->SetBackground(bg[0], bg[1], bg[2]);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(W, H);
  win->AddRenderer(ren);
  hvr::ApplyCameraPreset("mid-zoom", bounds, ren->GetActiveCamera());
  ren->ResetCameraClippingRange(bounds);
  win->Render();
  const std::vector<float> drawn = LastImage(mapper);
  int gw = 0, gh = 0;
  const std::vector<unsigned char> pixels = hvrtest::GrabRGB(win, gw, gh);

  // RenderImage on a renderer with no window, the same camera.
  vtkNew<vtkRenderer> bare;
  bare->SetActiveCamera(ren->GetActiveCamera());
  check(mapper->RenderImage(bare, vol, W, H), "RenderImage without a window renders");
  const std::vector<float> image = LastImage(mapper);
  check(drawn.size() == 4u * W * H && image.size() == drawn.size() &&
      std::memcmp(image.data(), drawn.data(), 4 * drawn.size()) == 0,
    "RenderImage's floats equal Render()'s, bit for bit");
  float lit = 0;
  for (size_t i = 3; i < image.size(); i += 4)
  {
    lit = std::max(lit, image[i]);
  }
  check(lit > 0.5f, "the scene is not empty (max opacity " + std::to_string(lit) + ")");

  // The window's pixels are the floats over the background (byte rounding, then the blend).
  int worst = 0;
  for (int p = 0; p < W * H && gw == W && gh == H; ++p)
  {
    for (int c = 0; c < 3; ++c)
    {
      const double v = std::round(255.0 * image[4 * p + c]) +
        std::round(255.0 * bg[c]) * (1.0 - std::round(255.0 * image[4 * p + 3]) / 255.0);
      worst = std::max(worst,
        std::abs(
          static_cast<int>(std::lround(std::min(255.0, v))) - static_cast<int>(pixels[3 * p + c])));
    }
  }
  std::cout << "window pixels against the floats over the background: max " << worst << "/255\n";
  check(gw == W && gh == H && worst <= 1, "the window shows the floats over the background");

  // The image size is the one asked for, whatever window there is.
  check(mapper->RenderImage(ren, vol, 2 * W, H) && LastImage(mapper).size() == 8u * W * H,
    "RenderImage renders the size asked for, not the window's");

  // An abort asked by the renderer's window stops the frame; the next one renders.
  vtkNew<vtkCallbackCommand> abort;
  abort->SetCallback(AbortAtOnce);
  const unsigned long tag = win->AddObserver(vtkCommand::AbortCheckEvent, abort);
  // vtkRenderWindow::CheckAbortStatus fires AbortCheckEvent at most every 0.2 s.
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  const bool aborted = !mapper->RenderImage(ren, vol, W, H) && mapper->GetLastFrameAborted();
  win->RemoveObserver(tag);
  check(aborted, "an abort from the renderer's window stops RenderImage");
  check(mapper->RenderImage(ren, vol, W, H) && !mapper->GetLastFrameAborted(),
    "the next RenderImage renders (the abort is not sticky)");

  // What Render() refuses, RenderImage refuses (no crash).
  vtkNew<hvrtest::MessageCounter> errors;
  mapper->AddObserver(vtkCommand::ErrorEvent, errors);
  check(!mapper->RenderImage(bare, vol, 0, 0), "a zero-size image is refused");
  check(!mapper->RenderImage(nullptr, vol, W, H) && errors->Errors > 0,
    "a null renderer is refused with an error");
  return check.Result();
}
