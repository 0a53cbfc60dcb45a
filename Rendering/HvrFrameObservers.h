// Progress and abort of a frame as VTK's unstructured-grid volume mappers do them (VTK glue):
// ProgressEvent (UpdateProgress) from 0 as the frame starts to 1 once it is over, drawn or
// not, and the render window's CheckAbortStatus() (which fires AbortCheckEvent) between
// chunks of work. The observers run in the middle of the render (between waves, with no
// OpenGL work of the mapper under way) and are given the window's OpenGL context and state
// back after each call.
#ifndef HvrFrameObservers_h
#define HvrFrameObservers_h

#include "HvrFrame.h"

class vtkAlgorithm;
class vtkRenderWindow;

/// algorithm->UpdateProgress(fraction), the window's OpenGL context and state kept (with
/// `openGL`: the frame is drawn into that window; without, the window is asked only for
/// aborts and its OpenGL is never touched, so it needs no X server).
void HvrReportProgress(vtkAlgorithm* algorithm,
  vtkRenderWindow* window,
  bool openGL,
  double fraction);

/// Sets the frame's Progress (HvrReportProgress below 1: the core reports 1 itself before the
/// image is drawn, which is the caller's to report once the frame is over) and Abort (the
/// window's CheckAbortStatus(); never with no window), both keeping the window's OpenGL
/// context and state where `openGL` says the frame uses it.
void HvrObserveFrame(vtkAlgorithm* algorithm,
  vtkRenderWindow* window,
  bool openGL,
  hvr::FrameOptions& options);

#endif
