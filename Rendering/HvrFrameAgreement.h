// What the ranks of a parallel frame agree on before anything collective of the frame (VTK
// glue): the viewport size, a usable camera on every rank, the union of their clipping
// ranges and of their scalar ranges; and the bounds of the whole distributed mesh.
#ifndef HvrFrameAgreement_h
#define HvrFrameAgreement_h

#include "HvrView.h"

#include <string>

class vtkMultiProcessController;
class vtkObject;
class vtkCamera;

/// The view of one frame and the scalar range of its transfer function.
struct HvrFrameView
{
  bool Ok = false;            ///< false: nothing is rendered (the reason was reported)
  hvr::View View;             ///< to sample with: the ranks' clipping ranges joined
  hvr::View ZBufferView;      ///< this rank's own camera, as its z-buffer was drawn
  double Range[2] = { 0, 1 }; ///< of the transfer function ([0, 1]: no finite scalar anywhere)
};

/// The view of the camera (HvrViewFromCamera, at the viewport's `aspect`) for an image of width x
/// height over a viewport of viewportWidth x viewportHeight, and the scalar range of this rank's
/// piece (`scalarRange`, null if it has no finite scalar). With a controller (`parallel`)
/// the ranks first agree (collective: one all-reduce) on the viewport size and a usable
/// camera, and reduce the clipping and scalar ranges. Every rank must sample the same
/// positions: equal cameras give equal matrices, but each rank may have reset its clipping
/// range to its own piece (plain VTK; ParaView gives every rank the range of the global
/// bounds). If the ranges differ, every rank replaces its depth mapping with the union of
/// them, computed the same way on every rank. Why nothing can be rendered is reported on
/// `owner` (an error; a warning for a zero-size viewport), and so is a failure to join the
/// ranks' clipping ranges, which cannot happen for valid views: the frame then goes on (it is
/// collective) with this rank's own range.
HvrFrameView HvrAgreeOnView(vtkObject* owner,
  vtkCamera* camera,
  double aspect,
  int width,
  int height,
  int viewportWidth,
  int viewportHeight,
  const double* scalarRange,
  vtkMultiProcessController* parallel);

/// The bounds of every rank's piece (`local`, null for an empty piece) joined into `global`
/// (collective with a controller of several processes, else this rank's). Returns false,
/// leaving `global` undefined, if every piece is empty.
bool HvrReduceBounds(vtkMultiProcessController* controller, const double* local, double global[6]);

#endif
