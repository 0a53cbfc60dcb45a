// Progress and abort of a long frame (many samples per ray), as a VTK application sees them:
//   - the mapper's ProgressEvent (vtkAlgorithm::UpdateProgress) goes from 0 to 1 through many
//     values in between, never backwards;
//   - an AbortCheckEvent observer on the render window that calls SetAbortRender(1) once the
//     frame has reported progress stops it: far fewer samples and much less time than the
//     whole frame, nothing drawn (the window is the background), no error or warning, the
//     statistics say "aborted": true, and progress still ends at 1;
//   - so does one that waits until the frame is well into its sampling (progress past 0.3):
//     some samples, but not all of them;
//   - the next render draws the whole picture again, bitwise the same as before.
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCallbackCommand.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace
{
struct Observed
{
  std::vector<double> Progress; ///< the mapper's ProgressEvent values of the current frame
  bool Armed = false;           ///< the abort observer stops the frame once progress > After
  double After = 0;
  int Checks = 0; ///< AbortCheckEvents seen
  int Aborts = 0; ///< of which set AbortRender
};

void OnProgress(vtkObject*, unsigned long, void* clientData, void* callData)
{
  static_cast<Observed*>(clientData)->Progress.push_back(*static_cast<double*>(callData));
}

void OnAbortCheck(vtkObject* caller, unsigned long, void* clientData, void*)
{
  Observed& o = *static_cast<Observed*>(clientData);
  ++o.Checks;
  if (o.Armed && !o.Progress.empty() && o.Progress.back() > o.After)
  {
    static_cast<vtkRenderWindow*>(caller)->SetAbortRender(1);
    ++o.Aborts;
  }
}

bool Has(const std::string& json, const std::string& text)
{
  return json.find(text) != std::string::npos;
}
} // namespace

int TestProgressAndAbort(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  const double lo[3] = { -1, -1, -1 }, hi[3] = { 1, 1, 1 };
  auto grid = hvrtest::HexGrid(
    8, lo, hi, [](double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); });
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 1, 0.8, 0.2);
  color->AddRGBPoint(1.8, 0.2, 0.3, 1);
  vtkNew<vtkPiecewiseFunction> opacity; // faint: no ray terminates early
  opacity->AddPoint(0.0, 0.3);
  opacity->AddPoint(1.8, 0.1);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(4.0);
  vtkNew<vtkHybridUnstructuredVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetNumberOfThreads(1); // a steady pace on a shared machine
  mapper->SetSamplesPerRay(30000);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(vol);
  ren->SetBackground(0.1, 0.2, 0.3);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(192, 160);
  win->AddRenderer(ren);
  ren->ResetCamera();

  Observed seen;
  vtkNew<vtkCallbackCommand> progress;
  progress->SetCallback(OnProgress);
  progress->SetClientData(&seen);
  mapper->AddObserver(vtkCommand::ProgressEvent, progress);
  vtkNew<vtkCallbackCommand> abortCheck;
  abortCheck->SetCallback(OnAbortCheck);
  abortCheck->SetClientData(&seen);
  win->AddObserver(vtkCommand::AbortCheckEvent, abortCheck);
  vtkNew<hvrtest::MessageCounter> messages;
  mapper->AddObserver(vtkCommand::ErrorEvent, messages);
  mapper->AddObserver(vtkCommand::WarningEvent, messages);

  // The background alone, to tell "nothing drawn" from a picture.
  vol->VisibilityOff();
  win->Render();
  int w = 0, h = 0;
  const std::vector<unsigned char> background = hvrtest::GrabRGB(win, w, h);
  vol->VisibilityOn();

  // 1. The whole frame: progress from 0 to 1, rising.
  win->Render();
  const std::string full = mapper->GetLastFrameStatistics();
  const std::vector<double> fullProgress = seen.Progress;
  const double fullSeconds = mapper->GetLastFrameSeconds();
  const vtkIdType fullSamples = mapper->GetLastNumberOfSamples();
  vtkNew<vtkFloatArray> fullImage;
  mapper->GetLastImage(fullImage);
  const std::vector<unsigned char> fullPixels = hvrtest::GrabRGB(win, w, h);
  std::cout << "whole frame: " << fullSeconds << " s, " << fullSamples << " samples, "
            << fullProgress.size() << " progress events, " << seen.Checks << " abort checks\n";
  const auto inside = std::count_if(
    fullProgress.begin(), fullProgress.end(), [](double f) { return f > 0 && f < 1; });
  check(fullProgress.size() >= 10 && inside >= 8,
    "many progress events between 0 and 1 (" + std::to_string(fullProgress.size()) + ", " +
      std::to_string(inside) + " inside)");
  check(!fullProgress.empty() && fullProgress.front() == 0.0 && fullProgress.back() == 1.0,
    "progress starts at 0 and ends at 1");
  check(std::is_sorted(fullProgress.begin(), fullProgress.end()), "progress never goes back");
  check(seen.Checks > 0, "the frame asks the render window's abort check");
  check(Has(full, "\"aborted\": false"), "the statistics say \"aborted\": false");
  check(fullPixels != background, "the whole frame draws the volume");
  check(fullSeconds > 0.5,
    "the whole frame is long enough to abort (" + std::to_string(fullSeconds) + " s)");

  // 2. Aborted once the frame has reported progress. CheckAbortStatus invokes AbortCheckEvent
  // at most five times a second: wait that long so the first check of the frame is asked.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  seen.Progress.clear();
  seen.Checks = 0;
  seen.Armed = true;
  messages->Reset();
  win->Render();
  seen.Armed = false;
  const std::string aborted = mapper->GetLastFrameStatistics();
  const double abortedSeconds = mapper->GetLastFrameSeconds();
  const vtkIdType abortedSamples = mapper->GetLastNumberOfSamples();
  vtkNew<vtkFloatArray> abortedImage;
  mapper->GetLastImage(abortedImage);
  const std::vector<unsigned char> abortedPixels = hvrtest::GrabRGB(win, w, h);
  std::cout << "aborted frame: " << abortedSeconds << " s, " << abortedSamples << " samples, "
            << seen.Progress.size() << " progress events, " << seen.Aborts << " abort(s)\n"
            << mapper->GetLastFrameSummary() << "\n";
  check(seen.Aborts >= 1, "the observer set AbortRender");
  check(Has(aborted, "\"aborted\": true") && mapper->GetLastFrameAborted(),
    "the statistics say \"aborted\": true (and GetLastFrameAborted)");
  check(abortedSamples * 2 < fullSamples,
    "far fewer samples than the whole frame (" + std::to_string(abortedSamples) + " of " +
      std::to_string(fullSamples) + ")");
  check(abortedSeconds * 2 < fullSeconds,
    "much less time than the whole frame (" + std::to_string(abortedSeconds) + " s of " +
      std::to_string(fullSeconds) + " s)");
  check(abortedPixels == background, "nothing drawn: the window is the background");
  check(abortedImage->GetNumberOfTuples() == 0, "no last image");
  check(messages->Errors == 0 && messages->Warnings == 0,
    "no error or warning (" + messages->Last + ")");
  check(!seen.Progress.empty() && seen.Progress.back() == 1.0 &&
      std::is_sorted(seen.Progress.begin(), seen.Progress.end()),
    "the aborted frame's progress still rises to 1");
  check(Has(mapper->GetLastFrameSummary(), ", aborted"), "the summary line says aborted");

  // 3. Aborted well into the sampling (which spans progress 0.05 to 0.65).
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  seen.Progress.clear();
  seen.Aborts = 0;
  seen.Armed = true;
  seen.After = 0.3;
  messages->Reset();
  win->Render();
  seen.Armed = false;
  const vtkIdType midSamples = mapper->GetLastNumberOfSamples();
  std::cout << "aborted mid-frame: " << mapper->GetLastFrameSummary() << "\n";
  check(seen.Aborts >= 1 && Has(mapper->GetLastFrameStatistics(), "\"aborted\": true"),
    "aborted mid-frame");
  check(midSamples > 0 && midSamples < fullSamples,
    "after some of the samples, not all (" + std::to_string(midSamples) + " of " +
      std::to_string(fullSamples) + ")");
  check(mapper->GetLastFrameSeconds() < fullSeconds, "in less time than the whole frame");
  check(hvrtest::GrabRGB(win, w, h) == background, "nothing drawn either");
  check(messages->Errors == 0 && messages->Warnings == 0, "no error or warning");

  // 4. The next render is whole again.
  seen.Progress.clear();
  win->Render();
  const std::string again = mapper->GetLastFrameStatistics();
  vtkNew<vtkFloatArray> againImage;
  mapper->GetLastImage(againImage);
  bool same = againImage->GetNumberOfTuples() == fullImage->GetNumberOfTuples() &&
    fullImage->GetNumberOfTuples() > 0;
  for (vtkIdType i = 0; same && i < 4 * fullImage->GetNumberOfTuples(); ++i)
  {
    same = againImage->GetValue(i) == fullImage->GetValue(i);
  }
  check(Has(again, "\"aborted\": false") && !mapper->GetLastFrameAborted(),
    "the next frame is not aborted");
  check(same, "the next frame's image is bitwise the whole frame's");
  check(hvrtest::GrabRGB(win, w, h) == fullPixels, "and the window shows it again");
  check(mapper->GetLastNumberOfSamples() == fullSamples, "with all the samples");
  return check.Result();
}
