// What a frame needs from VTK's renderer and volume, as the core's plain types (VTK glue):
// the camera, the transfer-function tables and the depth of opaque geometry already drawn.
#ifndef HvrFrameSetup_h
#define HvrFrameSetup_h

#include "HvrTransferFunction.h"
#include "HvrView.h"

#include <string>
#include <vector>

class vtkCamera;
class vtkRenderer;
class vtkVolumeProperty;

/// The camera as the core takes it (row-major, OpenGL conventions): a rigid world -> eye
/// transform and an eye -> clip projection that is a perspective frustum (possibly
/// asymmetric) or an orthographic box, with no skew and depth along the view direction.
struct HvrCameraMatrices
{
  double ModelView[16];
  double Projection[16];
};

/// The view of a renderer's active camera for its (tiled) viewport of width x height pixels,
/// from the camera's own matrices as VTK's OpenGL mappers take them:
/// GetModelViewTransformMatrix() and GetProjectionTransformMatrix(aspect, -1, 1), `aspect` being
/// the renderer's tiled aspect ratio (the viewport's width / height when there is no window). So
/// everything VTK's camera puts into its projection is honoured: window centre, parallel or
/// perspective projection, the tiles of a large screenshot (vtkRenderLargeImage,
/// vtkWindowToImageFilter scale, ParaView's SaveScreenshot at another resolution), the
/// off-axis frustum of screen corners and eye position, stereo eyes, a perspective view
/// shear, an explicit projection matrix of that kind. A projection that moves or turns the
/// eye (off-axis, stereo, shear) is brought into the core's form by moving that motion into
/// the model-view. Returns false with the reason in `error` for a camera the core cannot
/// render: a model-view that is not rigid (a ModelTransformMatrix or UserViewTransform that
/// scales or shears), a skewed or oblique projection (a parallel projection with a view
/// shear), a degenerate camera or image. `matrices` receives what the view was set from.
bool HvrViewFromCamera(vtkCamera* camera,
  double aspect,
  int width,
  int height,
  HvrCameraMatrices& matrices,
  hvr::View& view,
  std::string& error);

/// The view of `matrices` with the depth mapping of the projection replaced by one of
/// [nearDepth, farDepth] (view depths), e.g. the clipping range reduced over the ranks.
/// Returns false for a range the projection cannot take.
bool HvrViewWithDepthRange(const HvrCameraMatrices& matrices,
  int width,
  int height,
  double nearDepth,
  double farDepth,
  hvr::View& view);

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
/// width, height) as seen by `view` (infinity where nothing was drawn), into `depths`: one
/// per pixel of the view's image, which may be coarser than the viewport (an image sample
/// distance above 1: each ray takes the depth of the viewport pixel under its centre).
/// Returns false (and leaves depths alone) if the z-buffer cannot be read.
bool HvrDepthLimitFromZBuffer(vtkRenderer* ren,
  int x0,
  int y0,
  int width,
  int height,
  const hvr::View& view,
  std::vector<float>& depths);

#endif
