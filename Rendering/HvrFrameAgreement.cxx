#include "HvrFrameAgreement.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"
#include "vtkObject.h"
#include "vtkType.h"

#include "HvrFrameSetup.h"

#include <algorithm>
#include <sstream>

namespace
{
// What one rank brings to the agreement, and (after AgreeOnFrame) what the ranks agree on.
struct Terms
{
  bool ViewOk = false; ///< this rank can render its camera; after: every rank can
  int Viewport[2] = { 0, 0 };
  bool SameViewport = true; ///< after: every rank has the same viewport size
  bool SameDepth = true;    ///< after: every rank with a usable camera has the same range
  double Depth[2] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX }; ///< the clipping range, if ViewOk
  double Range[2] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX }; ///< the scalar range, empty if none
};

// Collective: minima of each term and of its negation, so that one MIN reduction gives both
// ends.
Terms AgreeOnFrame(vtkMultiProcessController* controller, const Terms& t)
{
  double agree[11] = { t.ViewOk ? 1.0 : 0.0,
    static_cast<double>(t.Viewport[0]),
    -static_cast<double>(t.Viewport[0]),
    static_cast<double>(t.Viewport[1]),
    -static_cast<double>(t.Viewport[1]),
    t.Depth[0],
    -t.Depth[1],
    t.ViewOk ? -t.Depth[0] : VTK_DOUBLE_MAX,
    t.ViewOk ? t.Depth[1] : VTK_DOUBLE_MAX,
    t.Range[0],
    -t.Range[1] };
  double out[11];
  controller->AllReduce(agree, out, 11, vtkCommunicator::MIN_OP);
  Terms all = t;
  all.ViewOk = out[0] != 0.0;
  all.SameViewport = out[1] == -out[2] && out[3] == -out[4];
  all.SameDepth = out[5] == -out[7] && -out[6] == out[8];
  all.Depth[0] = out[5];
  all.Depth[1] = -out[6];
  all.Range[0] = out[9];
  all.Range[1] = -out[10];
  return all;
}

// Why nothing can be rendered, or empty.
std::string Refusal(const Terms& mine,
  const Terms& all,
  int width,
  int height,
  const std::string& cameraError,
  bool& warning)
{
  std::ostringstream m;
  warning = false;
  if (all.SameViewport && !all.ViewOk && mine.ViewOk && width > 0 && height > 0)
  {
    m << "Another rank cannot render this frame; nothing is rendered.";
  }
  else if (width <= 0 || height <= 0)
  {
    warning = true;
    m << "Zero-size viewport (" << width << " x " << height << "): nothing to render.";
  }
  else if (!mine.ViewOk)
  {
    m << "Cannot render this camera: " << cameraError << ".";
  }
  else if (!all.SameViewport)
  {
    m << "The ranks disagree on the viewport size; nothing is rendered.";
  }
  return m.str();
}
} // namespace

HvrFrameView HvrAgreeOnView(vtkObject* owner,
  vtkCamera* camera,
  double aspect,
  int width,
  int height,
  int viewportWidth,
  int viewportHeight,
  const double* scalarRange,
  vtkMultiProcessController* parallel)
{
  HvrFrameView v;
  // The camera's own matrices for this tile of the viewport; the z-buffer is converted with
  // this rank's projection as it is.
  HvrCameraMatrices matrices;
  std::string cameraError;
  Terms mine;
  mine.ViewOk =
    HvrViewFromCamera(camera, aspect, width, height, matrices, v.ZBufferView, cameraError);
  mine.Viewport[0] = viewportWidth;
  mine.Viewport[1] = viewportHeight;
  if (mine.ViewOk)
  {
    mine.Depth[0] = v.ZBufferView.NearDepth();
    mine.Depth[1] = v.ZBufferView.FarDepth();
  }
  if (scalarRange)
  {
    std::copy(scalarRange, scalarRange + 2, mine.Range);
  }
  const Terms all = parallel ? AgreeOnFrame(parallel, mine) : mine;
  bool warning = false;
  const std::string refusal = Refusal(mine, all, width, height, cameraError, warning);
  if (!refusal.empty() && warning)
  {
    vtkWarningWithObjectMacro(owner, << refusal);
  }
  else if (!refusal.empty())
  {
    vtkErrorWithObjectMacro(owner, << refusal);
  }
  if (!refusal.empty())
  {
    return v;
  }
  v.Ok = true;
  v.View = v.ZBufferView;
  if (!all.SameDepth &&
    !HvrViewWithDepthRange(matrices, width, height, all.Depth[0], all.Depth[1], v.View))
  {
    vtkWarningWithObjectMacro(owner,
      "The ranks' clipping ranges cannot be joined (" << all.Depth[0] << " .. " << all.Depth[1]
                                                      << "); rendering with this rank's own.");
    v.View = v.ZBufferView;
  }
  if (all.Range[0] <= all.Range[1])
  {
    std::copy(all.Range, all.Range + 2, v.Range); // else no finite scalar: any table will do
  }
  return v;
}

bool HvrReduceBounds(vtkMultiProcessController* controller, const double* b, double bounds[6])
{
  // Minima of (lo, -hi) per axis; an empty piece contributes nothing.
  double local[6] = {
    VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX
  };
  if (b)
  {
    for (int k = 0; k < 3; ++k)
    {
      local[2 * k] = b[2 * k];
      local[2 * k + 1] = -b[2 * k + 1];
    }
  }
  double global[6];
  std::copy(local, local + 6, global);
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
  }
  for (int k = 0; k < 3; ++k)
  {
    bounds[2 * k] = global[2 * k];
    bounds[2 * k + 1] = -global[2 * k + 1];
  }
  return global[0] != VTK_DOUBLE_MAX;
}
