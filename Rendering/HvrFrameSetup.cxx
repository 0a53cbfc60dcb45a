#include "HvrFrameSetup.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkMatrix4x4.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolumeProperty.h"

#include "HvrInteractive.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace
{
// Relative size below which a structural zero of the matrices (skew, a depth that varies
// across the image) is taken as rounding: VTK computes the matrices in double, so products
// such as the off-axis world-to-screen turn leave errors of about 1e-16.
constexpr double Tolerance = 1e-9;

double Dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double Norm(const double* a)
{
  return std::sqrt(Dot(a, a));
}

void Cross(const double* a, const double* b, double* c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

std::string Number(double v)
{
  char s[32];
  std::snprintf(s, sizeof(s), "%.6g", v);
  return s;
}

// Empty if the 3x3 part of mv is orthonormal and its last row is (0, 0, 0, 1), else what
// it is instead.
std::string NotRigid(const double mv[16])
{
  double worst = 0;
  for (int r = 0; r < 3; ++r)
  {
    for (int q = 0; q < 3; ++q)
    {
      worst = std::max(worst, std::fabs(Dot(mv + 4 * r, mv + 4 * q) - (r == q ? 1.0 : 0.0)));
    }
  }
  if (!(worst < Tolerance))
  {
    double dots[3] = { Dot(mv, mv + 4), Dot(mv, mv + 8), Dot(mv + 4, mv + 8) };
    return "the camera's model-view matrix (world to eye) is not a rotation and a translation: "
           "its 3x3 part has rows of lengths " +
      Number(Norm(mv)) + ", " + Number(Norm(mv + 4)) + ", " + Number(Norm(mv + 8)) +
      " with dot products " + Number(dots[0]) + ", " + Number(dots[1]) + ", " + Number(dots[2]) +
      " (a ModelTransformMatrix or UserViewTransform that scales or shears); scale the volume "
      "instead (vtkVolume's scale or user matrix)";
  }
  if (mv[12] != 0 || mv[13] != 0 || mv[14] != 0 || mv[15] != 1)
  {
    return "the camera's model-view matrix (world to eye) is projective: its last row is (" +
      Number(mv[12]) + ", " + Number(mv[13]) + ", " + Number(mv[14]) + ", " + Number(mv[15]) +
      ") instead of (0, 0, 0, 1)";
  }
  return std::string();
}

// A projection p = K [R | t] taken apart (see Factor): p with w normalized, the view
// direction and eye position in eye coordinates, and the image axes of K.
struct Factors
{
  double q[16];
  bool ortho = false;
  double d[3];                   ///< the view direction
  double e[3] = { 0, 0, 0 };     ///< the eye position (the origin for a box)
  double right[3], up[3];        ///< the image axes
  double fx = 0, fy = 0;         ///< K's focal lengths (or scales)
  double cx = 0, cy = 0, kz = 0; ///< x and y along d, depth along d
};

// The same projection with w normalized: |w's linear part| = 1 (perspective: w is then
// the depth along the view direction) or w = 1 (orthographic).
std::string NormalizeW(const double p[16], Factors& f)
{
  const double* lw = p + 12;
  const double k = Norm(lw);
  f.ortho = !(k > Tolerance * std::fabs(p[15]));
  const double s = f.ortho ? (p[15] != 0 ? 1.0 / p[15] : 0.0) : 1.0 / k;
  if (!(s != 0) || !std::isfinite(s))
  {
    return "the projection's w row is zero";
  }
  for (int i = 0; i < 16; ++i)
  {
    f.q[i] = p[i] * s;
  }
  return std::string();
}

// The view direction d and (perspective) the eye position e, in eye coordinates.
std::string FindViewDirectionAndEye(Factors& f)
{
  const double *lx = f.q, *ly = f.q + 4, *lz = f.q + 8;
  double* d = f.d;
  if (f.ortho)
  {
    // Rays are parallel and x, y constant along them: along lx x ly, towards growing depth.
    Cross(lx, ly, d);
    const double n = Norm(d);
    if (!(n > 0))
    {
      return "the projection is degenerate (its x and y rows are parallel)";
    }
    const double sign = Dot(lz, d) < 0 ? -1.0 : 1.0;
    for (int i = 0; i < 3; ++i)
    {
      d[i] *= sign / n;
    }
    return std::string();
  }
  for (int i = 0; i < 3; ++i)
  {
    d[i] = f.q[12 + i];
  }
  // The eye: x, y and w are zero there.
  double c[3];
  Cross(ly, d, c);
  const double det = Dot(lx, c);
  if (!(std::fabs(det) > Tolerance * Norm(lx) * Norm(ly)))
  {
    return "the projection is degenerate (its x, y and w rows are dependent)";
  }
  const double b[3] = { -f.q[3], -f.q[7], -f.q[15] };
  // Cramer's rule on the rows lx, ly, d.
  double a0[3], a1[3], a2[3];
  Cross(ly, d, a0);
  Cross(d, lx, a1);
  Cross(lx, ly, a2);
  for (int i = 0; i < 3; ++i)
  {
    f.e[i] = (b[0] * a0[i] + b[1] * a1[i] + b[2] * a2[i]) / det;
  }
  return std::string();
}

// y = fy Up + cy d, x = fx Right + skew Up + cx d, depth = kz d (+ nothing across); the
// reason if the image axes are not perpendicular or the depth varies across the view.
std::string FindImageAxes(Factors& f)
{
  const double *lx = f.q, *ly = f.q + 4, *lz = f.q + 8;
  const double* d = f.d;
  double* up = f.up;
  double* right = f.right;
  f.cy = Dot(ly, d);
  for (int i = 0; i < 3; ++i)
  {
    up[i] = ly[i] - f.cy * d[i];
  }
  f.fy = Norm(up);
  f.cx = Dot(lx, d);
  double skew = 0;
  if (f.fy > 0)
  {
    for (int i = 0; i < 3; ++i)
    {
      up[i] /= f.fy;
    }
    skew = Dot(lx, up);
    for (int i = 0; i < 3; ++i)
    {
      right[i] = lx[i] - f.cx * d[i] - skew * up[i];
    }
    f.fx = Norm(right);
  }
  if (!(f.fx > 0) || !(f.fy > 0) || !std::isfinite(f.fx) || !std::isfinite(f.fy))
  {
    return "the projection is degenerate (it maps the view to a line or a point)";
  }
  for (int i = 0; i < 3; ++i)
  {
    right[i] /= f.fx;
  }
  if (std::fabs(skew) > Tolerance * f.fx)
  {
    return "the projection is skewed (its image axes are not perpendicular: skew " +
      Number(skew / f.fx) + ")";
  }
  f.kz = Dot(lz, d);
  const double across[3] = { lz[0] - f.kz * d[0], lz[1] - f.kz * d[1], lz[2] - f.kz * d[2] };
  if (Norm(across) > Tolerance * Norm(lz))
  {
    return f.ortho ? "the parallel projection is oblique (a view shear: its rays are not "
                     "perpendicular to its depth planes)"
                   : "the projection's depth planes are not perpendicular to the view direction";
  }
  return std::string();
}

// mvOut = [R | t] mv: rows right, up, -d; the eye goes to the origin.
void WriteModelView(const Factors& f, const double mv[16], double mvOut[16])
{
  double rt[16] = { 0 };
  for (int i = 0; i < 3; ++i)
  {
    rt[i] = f.right[i];
    rt[4 + i] = f.up[i];
    rt[8 + i] = -f.d[i];
  }
  for (int r = 0; r < 3; ++r)
  {
    rt[4 * r + 3] = -Dot(rt + 4 * r, f.e);
  }
  rt[15] = 1;
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      double v = 0;
      for (int j = 0; j < 4; ++j)
      {
        v += rt[4 * r + j] * mv[4 * j + c];
      }
      mvOut[4 * r + c] = v;
    }
  }
}

// pOut = K in the core's form: a frustum or box matrix.
void WriteProjection(const Factors& f, double pOut[16])
{
  for (int i = 0; i < 16; ++i)
  {
    pOut[i] = 0;
  }
  pOut[0] = f.fx;
  pOut[5] = f.fy;
  pOut[10] = -f.kz;
  if (f.ortho)
  {
    pOut[3] = f.q[3];
    pOut[7] = f.q[7];
    pOut[11] = f.q[11];
    pOut[15] = 1;
  }
  else
  {
    pOut[2] = -f.cx;
    pOut[6] = -f.cy;
    pOut[11] = Dot(f.q + 8, f.e) + f.q[11];
    pOut[14] = -1;
  }
}

// Writes p = K [R | t] with K in the core's form (a frustum or box matrix: x from x and z,
// y from y and z, depth from z only) and [R | t] rigid: mvOut = [R | t] mv, pOut = K. This is
// what an off-axis frustum (its eye position and turned screen), a stereo eye or a
// perspective view shear put into VTK's projection: a move or turn of the eye. Returns the
// reason if p is none of these.
std::string Factor(const double mv[16], const double p[16], double mvOut[16], double pOut[16])
{
  Factors f;
  std::string error = NormalizeW(p, f);
  if (error.empty())
  {
    error = FindViewDirectionAndEye(f);
  }
  if (error.empty())
  {
    error = FindImageAxes(f);
  }
  if (!error.empty())
  {
    return error;
  }
  WriteModelView(f, mv, mvOut);
  WriteProjection(f, pOut);
  return std::string();
}
} // namespace

bool HvrViewFromCamera(vtkCamera* cam,
  double aspect,
  int width,
  int height,
  HvrCameraMatrices& m,
  hvr::View& view,
  std::string& error)
{
  error.clear();
  const double* mv = cam->GetModelViewTransformMatrix()->GetData();
  const double* p = cam->GetProjectionTransformMatrix(aspect, -1, 1)->GetData();
  std::copy(mv, mv + 16, m.ModelView);
  std::copy(p, p + 16, m.Projection);
  error = NotRigid(mv);
  if (!error.empty())
  {
    return false;
  }
  if (view.SetFromMatrices(mv, p, width, height))
  {
    return true; // already in the core's form: window centre, tiles, parallel or not
  }
  error = Factor(mv, p, m.ModelView, m.Projection);
  if (!error.empty())
  {
    return false;
  }
  if (view.SetFromMatrices(m.ModelView, m.Projection, width, height))
  {
    return true;
  }
  if (width > hvr::View::MaxImageSize || height > hvr::View::MaxImageSize)
  {
    error = "the image (" + std::to_string(width) + " x " + std::to_string(height) +
      ") is larger than " + std::to_string(hvr::View::MaxImageSize) + " pixels across";
  }
  else
  {
    error = "degenerate camera (position equals focal point, view up parallel to the view "
            "direction, a clipping range that is empty or starts at or behind the eye, or an "
            "invalid view angle or parallel scale)";
  }
  return false;
}

bool HvrViewWithDepthRange(const HvrCameraMatrices& m,
  int width,
  int height,
  double n,
  double f,
  hvr::View& view)
{
  double p[16];
  std::copy(m.Projection, m.Projection + 16, p);
  // OpenGL's mappings of [n, f] to [-1, 1], in the form HvrViewFromCamera leaves.
  const bool ortho = p[14] == 0;
  p[10] = ortho ? -2.0 / (f - n) : -(f + n) / (f - n);
  p[11] = ortho ? -(f + n) / (f - n) : -2.0 * f * n / (f - n);
  return view.SetFromMatrices(m.ModelView, p, width, height);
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

// The colour and opacity of the property's functions at scalar v.
void EvaluateProperty(vtkVolumeProperty* prop, bool gray, double v, double out[4])
{
  if (gray)
  {
    out[0] = out[1] = out[2] = prop->GetGrayTransferFunction(0)->GetValue(v);
  }
  else
  {
    prop->GetRGBTransferFunction(0)->GetColor(v, out);
  }
  out[3] = prop->GetScalarOpacity(0)->GetValue(v);
}

// The exact model from the functions' nodes within the range (and the range's ends), if the
// functions are piecewise linear in RGB. Two nodes at one scalar (a step, with
// AllowDuplicateScalars) become two breakpoints one double ulp apart, with the values just
// below and just above it (the model is continuous; a single breakpoint there made the step a
// ramp to the next node: 23% of opacity off at a step half-way through a block).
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
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> x, rgba;
  for (size_t i = 0; i < xs.size(); ++i)
  {
    const double v = xs[i];
    if (v < range[0] || v > range[1] || (!x.empty() && !(v > x.back())))
    {
      continue;
    }
    const bool step = i + 1 < xs.size() && xs[i + 1] == v && v > range[0] && v < range[1];
    double c[4];
    EvaluateProperty(prop, gray, step ? std::nextafter(v, -inf) : v, c);
    x.push_back(v);
    rgba.insert(rgba.end(), c, c + 4);
    if (step)
    {
      EvaluateProperty(prop, gray, std::nextafter(v, inf), c);
      x.push_back(std::nextafter(v, inf));
      rgba.insert(rgba.end(), c, c + 4);
    }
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
  std::vector<float> full(static_cast<size_t>(width) * height);
  if (!window->GetZbufferData(x0, y0, x0 + width - 1, y0 + height - 1, full.data()))
  {
    return false;
  }
  if (view.Width() == width && view.Height() == height)
  {
    depths.swap(full);
  }
  else
  {
    hvr::PointSampleImage(full, width, height, view.Width(), view.Height(), depths);
  }
  for (float& z : depths)
  {
    z = z >= 1.f ? std::numeric_limits<float>::infinity()
                 : static_cast<float>(view.DepthFromNDC(2.0 * z - 1.0));
  }
  return true;
}
