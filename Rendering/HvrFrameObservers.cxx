#include "HvrFrameObservers.h"

#include "vtkAlgorithm.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkRenderWindow.h"

namespace
{
// Runs an observer call (ProgressEvent, AbortCheckEvent) from inside the render so that the
// render goes on with the window's OpenGL context current and its state as VTK recorded it.
// An observer that paints leaves another context or framebuffer bound: ParaView's progress
// bar repaints itself at once (pqProgressWidget::updateUI), and Qt composes the window with
// an OpenGL context of its own, after which the image was drawn into the wrong framebuffer
// (the GUI showed the background only).
template<class F>
void KeepOpenGL(vtkRenderWindow* window, bool openGL, F&& call)
{
  vtkOpenGLRenderWindow* gl = openGL ? vtkOpenGLRenderWindow::SafeDownCast(window) : nullptr;
  vtkOpenGLState* state = gl ? gl->GetState() : nullptr;
  if (state)
  {
    state->Push();
  }
  call();
  if (state)
  {
    if (!gl->IsCurrent())
    {
      gl->MakeCurrent();
    }
    state->Pop();
  }
}
} // namespace

void HvrReportProgress(vtkAlgorithm* algorithm,
  vtkRenderWindow* window,
  bool openGL,
  double fraction)
{
  KeepOpenGL(window, openGL, [algorithm, fraction]() { algorithm->UpdateProgress(fraction); });
}

void HvrObserveFrame(vtkAlgorithm* algorithm,
  vtkRenderWindow* window,
  bool openGL,
  hvr::FrameOptions& options)
{
  options.Progress = [algorithm, window, openGL](double f)
  {
    if (f < 1.0)
    {
      HvrReportProgress(algorithm, window, openGL, f);
    }
  };
  options.Abort = [window, openGL]()
  {
    bool abort = false;
    KeepOpenGL(
      window, openGL, [window, &abort]() { abort = window && window->CheckAbortStatus() != 0; });
    return abort;
  };
}
