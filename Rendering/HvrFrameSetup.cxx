#include "HvrFrameSetup.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkMath.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

bool HvrCameraFromRenderer(vtkRenderer* ren, int width, int height, hvr::Camera& hc)
{
  vtkCamera* cam = ren->GetActiveCamera();
  cam->GetPosition(hc.Position);
  cam->GetFocalPoint(hc.FocalPoint);
  cam->GetViewUp(hc.ViewUp);
  hc.Parallel = cam->GetParallelProjection() != 0;
  hc.ParallelScale = cam->GetParallelScale();
  hc.ViewAngle = cam->GetViewAngle();
  if (cam->GetUseHorizontalViewAngle() && height > 0)
  {
    const double aspect = static_cast<double>(width) / height;
    hc.ViewAngle = 2.0 * std::atan(std::tan(hc.ViewAngle * 0.5 * vtkMath::Pi() / 180.0) / aspect) *
      180.0 / vtkMath::Pi();
  }
  double clip[2];
  cam->GetClippingRange(clip);
  hc.Near = clip[0];
  hc.Far = clip[1];
  const double* wc = cam->GetWindowCenter();
  return wc[0] == 0 && wc[1] == 0 && !cam->GetUseOffAxisProjection();
}

namespace
{
// The nodes of a piecewise function that is linear between them (midpoint 0.5, sharpness 0)
// and clamped beyond them, appended to xs; false otherwise.
bool LinearNodes(vtkPiecewiseFunction* f, std::vector<double>& xs)
{
  if (!f || !f->GetClamping())
  {
    return false;
  }
  for (int i = 0; i < f->GetSize(); ++i)
  {
    double v[4];
    f->GetNodeValue(i, v);
    if (v[2] != 0.5 || v[3] != 0.0)
    {
      return false;
    }
    xs.push_back(v[0]);
  }
  return true;
}

bool LinearNodes(vtkColorTransferFunction* f, std::vector<double>& xs)
{
  if (!f || !f->GetClamping() || f->GetColorSpace() != VTK_CTF_RGB ||
    f->GetScale() != VTK_CTF_LINEAR)
  {
    return false;
  }
  for (int i = 0; i < f->GetSize(); ++i)
  {
    double v[6];
    f->GetNodeValue(i, v);
    if (v[4] != 0.5 || v[5] != 0.0)
    {
      return false;
    }
    xs.push_back(v[0]);
  }
  return true;
}

// The exact model from the functions' nodes within the range (and the range's ends), if the
// functions are piecewise linear in RGB.
void SetNodeModel(vtkVolumeProperty* prop, const double range[2], hvr::TransferFunction& tf)
{
  std::vector<double> xs = { range[0], range[1] };
  const bool gray = prop->GetColorChannels(0) == 1;
  const bool linear = LinearNodes(prop->GetScalarOpacity(0), xs) &&
    (gray ? LinearNodes(prop->GetGrayTransferFunction(0), xs)
          : LinearNodes(prop->GetRGBTransferFunction(0), xs));
  if (!linear || !(range[1] > range[0]))
  {
    return;
  }
  std::sort(xs.begin(), xs.end());
  std::vector<double> x, rgba;
  for (const double v : xs)
  {
    if (v < range[0] || v > range[1] || (!x.empty() && !(v > x.back())))
    {
      continue;
    }
    x.push_back(v);
    double c[3];
    if (gray)
    {
      c[0] = c[1] = c[2] = prop->GetGrayTransferFunction(0)->GetValue(v);
    }
    else
    {
      prop->GetRGBTransferFunction(0)->GetColor(v, c);
    }
    rgba.insert(rgba.end(), { c[0], c[1], c[2], prop->GetScalarOpacity(0)->GetValue(v) });
  }
  tf.SetModel(x, rgba);
}
} // namespace

void HvrTransferFunctionFromProperty(vtkVolumeProperty* prop,
  const double range[2],
  int n,
  bool exactModel,
  hvr::TransferFunction& tf)
{
  std::vector<float> rgb(3 * static_cast<size_t>(n)), opacity(n);
  if (prop->GetColorChannels(0) == 1)
  {
    std::vector<float> gray(n);
    prop->GetGrayTransferFunction(0)->GetTable(range[0], range[1], n, gray.data());
    for (int i = 0; i < n; ++i)
    {
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = gray[i];
    }
  }
  else
  {
    prop->GetRGBTransferFunction(0)->GetTable(range[0], range[1], n, rgb.data());
  }
  prop->GetScalarOpacity(0)->GetTable(range[0], range[1], n, opacity.data());
  const double unit = prop->GetScalarOpacityUnitDistance(0);
  tf.Set(range[0], range[1], rgb, opacity, unit > 0 ? unit : 1.0);
  if (exactModel)
  {
    SetNodeModel(prop, range, tf);
  }
}

bool HvrDepthLimitFromZBuffer(vtkRenderer* ren,
  int x0,
  int y0,
  int width,
  int height,
  const hvr::View& view,
  std::vector<float>& depths)
{
  vtkRenderWindow* window = ren->GetRenderWindow();
  if (!window || !view.IsValid())
  {
    return false;
  }
  depths.resize(static_cast<size_t>(width) * height);
  if (!window->GetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1, depths.data()))
  {
    return false;
  }
  for (float& z : depths)
  {
    z = z >= 1.f ? std::numeric_limits<float>::infinity()
                 : static_cast<float>(view.DepthFromNDC(2.0 * z - 1.0));
  }
  return true;
}
