// What a frame needs from VTK's renderer and volume, as the core's plain types (VTK glue):
// the camera, the transfer-function tables and the depth of opaque geometry already drawn.
#ifndef HvrFrameSetup_h
#define HvrFrameSetup_h

#include "HvrTransferFunction.h"
#include "HvrView.h"

#include <vector>

class vtkRenderer;
class vtkVolumeProperty;

/// The renderer's active camera for an image of width x height (vertical view angle, so a
/// horizontal one is converted). Returns false if the camera uses a window centre or an
/// off-axis projection, which the core does not support (the camera is then centred).
bool HvrCameraFromRenderer(vtkRenderer* ren, int width, int height, hvr::Camera& camera);

/// The volume property's colour (RGB or gray) and scalar-opacity functions sampled at `size`
/// scalars over range, with its ScalarOpacityUnitDistance (1 if not positive). With
/// `exactModel`, and functions that are piecewise linear in RGB (RGB colour space, every
/// node's midpoint 0.5 and sharpness 0, clamping on), their own nodes become the model the
/// exact integration integrates (TransferFunction::SetModel); else the table is the model.
void HvrTransferFunctionFromProperty(vtkVolumeProperty* property,
  const double range[2],
  int size,
  bool exactModel,
  hvr::TransferFunction& tf);

/// View depths of the opaque geometry in the renderer's z-buffer over the viewport (x0, y0,
/// width, height) as seen by `view` (infinity where nothing was drawn), into `depths`.
/// Returns false (and leaves depths alone) if the z-buffer cannot be read.
bool HvrDepthLimitFromZBuffer(vtkRenderer* ren,
  int x0,
  int y0,
  int width,
  int height,
  const hvr::View& view,
  std::vector<float>& depths);

#endif
