#include "HvrView.h"

#include <algorithm>
#include <cmath>

namespace hvr
{
namespace
{
double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
void Cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
bool Normalize(double v[3])
{
  const double n = std::sqrt(Dot(v, v));
  if (!(n > 0) || !std::isfinite(n))
  {
    return false;
  }
  v[0] /= n;
  v[1] /= n;
  v[2] /= n;
  return true;
}
} // namespace

bool View::Set(const Camera& camera, int width, int height)
{
  this->Valid = false;
  if (width <= 0 || height <= 0 || width > MaxImageSize || height > MaxImageSize)
  {
    return false;
  }
  this->W = width;
  this->H = height;
  this->Ortho = camera.Parallel;
  for (int i = 0; i < 3; ++i)
  {
    this->Eye[i] = camera.Position[i];
    this->Dir[i] = camera.FocalPoint[i] - camera.Position[i];
  }
  if (!Normalize(this->Dir))
  {
    return false;
  }
  double up[3] = { camera.ViewUp[0], camera.ViewUp[1], camera.ViewUp[2] };
  Cross(this->Dir, up, this->Right);
  if (!Normalize(this->Right))
  {
    return false;
  }
  Cross(this->Right, this->Dir, this->Up);
  if (!Normalize(this->Up))
  {
    return false;
  }
  const double aspect = static_cast<double>(width) / height;
  if (this->Ortho)
  {
    if (!(camera.ParallelScale > 0) || !std::isfinite(camera.ParallelScale))
    {
      return false;
    }
    this->ScaleY = camera.ParallelScale;
  }
  else
  {
    if (!(camera.ViewAngle > 0 && camera.ViewAngle < 180))
    {
      return false;
    }
    this->ScaleY = std::tan(camera.ViewAngle * 0.5 * 3.14159265358979323846 / 180.0);
  }
  this->ScaleX = this->ScaleY * aspect;
  this->CenterX = camera.WindowCenter[0];
  this->CenterY = camera.WindowCenter[1];
  this->Near = camera.Near;
  this->Far = camera.Far;
  if (!(this->Far > this->Near) || (!this->Ortho && !(this->Near > 0)) ||
    !std::isfinite(this->CenterX) || !std::isfinite(this->CenterY))
  {
    return false;
  }
  // OpenGL's depth mappings of [Near, Far] to [-1, 1].
  const double n = this->Near, f = this->Far;
  this->DepthA = this->Ortho ? 0.5 * (f - n) : 2.0 * f * n / (f - n);
  this->DepthB = this->Ortho ? n + 0.5 * (f - n) : (f + n) / (f - n);
  this->Valid = true;
  return true;
}

bool View::SetFromMatrices(const double mv[16], const double p[16], int width, int height)
{
  this->Valid = false;
  if (width <= 0 || height <= 0 || width > MaxImageSize || height > MaxImageSize)
  {
    return false;
  }
  // World -> eye must be rigid: rows Right, Up and -Dir orthonormal.
  double rows[3][3];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      rows[r][c] = mv[4 * r + c];
    }
  }
  for (int r = 0; r < 3; ++r)
  {
    for (int q = 0; q < 3; ++q)
    {
      if (!(std::fabs(Dot(rows[r], rows[q]) - (r == q ? 1.0 : 0.0)) < 1e-9))
      {
        return false;
      }
    }
  }
  if (mv[12] != 0 || mv[13] != 0 || mv[14] != 0 || mv[15] != 1)
  {
    return false;
  }
  for (int c = 0; c < 3; ++c)
  {
    this->Right[c] = rows[0][c];
    this->Up[c] = rows[1][c];
    this->Dir[c] = -rows[2][c];
  }
  // Eye position: -R^T t.
  for (int c = 0; c < 3; ++c)
  {
    this->Eye[c] = -(rows[0][c] * mv[3] + rows[1][c] * mv[7] + rows[2][c] * mv[11]);
  }
  // x_ndc depends on x and z only, y_ndc on y and z only.
  if (p[1] != 0 || p[4] != 0 || p[8] != 0 || p[9] != 0 || !(p[0] != 0) || !(p[5] != 0))
  {
    return false;
  }
  this->W = width;
  this->H = height;
  this->ScaleX = 1.0 / p[0];
  this->ScaleY = 1.0 / p[5];
  if (p[12] == 0 && p[13] == 0 && p[14] == -1 && p[15] == 0 && p[3] == 0 && p[7] == 0)
  {
    // Perspective: x_ndc = (p0 x_e + p2 z_e) / -z_e, so a = x_e / z = (x_ndc + p2) / p0 with
    // z = -z_e; the view depth of an NDC depth is p11 / (zndc + p10).
    this->Ortho = false;
    this->CenterX = p[2];
    this->CenterY = p[6];
    this->DepthA = -p[11];
    this->DepthB = -p[10];
  }
  else if (p[12] == 0 && p[13] == 0 && p[14] == 0 && p[15] == 1 && p[2] == 0 && p[6] == 0)
  {
    // Orthographic: x_ndc = p0 x_e + p3, so a = (x_ndc - p3) / p0; z = -(zndc - p11) / p10.
    this->Ortho = true;
    this->CenterX = -p[3];
    this->CenterY = -p[7];
    this->DepthA = -1.0 / p[10];
    this->DepthB = p[11] / p[10];
  }
  else
  {
    return false;
  }
  this->Near = this->DepthFromNDC(-1.0);
  this->Far = this->DepthFromNDC(1.0);
  if (!(this->ScaleX > 0) || !(this->ScaleY > 0) || !(this->Far > this->Near) ||
    (!this->Ortho && !(this->Near > 0)) || !std::isfinite(this->Far))
  {
    return false;
  }
  this->Valid = true;
  return true;
}

void View::ToView(const double world[3], double view[3]) const
{
  const double d[3] = { world[0] - this->Eye[0], world[1] - this->Eye[1], world[2] - this->Eye[2] };
  view[0] = Dot(d, this->Right);
  view[1] = Dot(d, this->Up);
  view[2] = Dot(d, this->Dir);
}

double View::ScreenX(const double v[3]) const
{
  const double a = this->Ortho ? v[0] : v[0] / v[2];
  return (a / this->ScaleX - this->CenterX + 1.0) * 0.5 * this->W;
}

double View::ScreenY(const double v[3]) const
{
  const double b = this->Ortho ? v[1] : v[1] / v[2];
  return (b / this->ScaleY - this->CenterY + 1.0) * 0.5 * this->H;
}

double View::LengthPerDepth(int px, int py) const
{
  if (this->Ortho)
  {
    return 1.0;
  }
  const double a = this->RayA(px), b = this->RayB(py);
  return std::sqrt(a * a + b * b + 1.0);
}

double View::DepthFromNDC(double zndc) const
{
  // Inverse of the OpenGL depth mappings: perspective DepthA / (DepthB - zndc), i.e.
  // 2 f n / ((f + n) - zndc (f - n)); orthographic DepthB + zndc DepthA.
  if (this->Ortho)
  {
    return this->DepthB + zndc * this->DepthA;
  }
  return this->DepthA / (this->DepthB - zndc);
}

int64_t DepthSampling::FirstAtOrAfter(double z) const
{
  if (this->Count <= 0 || std::isnan(z))
  {
    return this->Count;
  }
  double x = (z - this->Begin) / this->Step - 0.5;
  x = std::min(std::max(x, -1.0), static_cast<double>(this->Count));
  int64_t k = static_cast<int64_t>(std::ceil(x));
  // Fix the rounding so that the answer is exact with respect to Depth().
  while (k < this->Count && this->Depth(k) < z)
  {
    ++k;
  }
  while (k > 0 && this->Depth(k - 1) >= z)
  {
    --k;
  }
  return std::max<int64_t>(k, 0);
}

int64_t DepthSampling::LastAtOrBefore(double z) const
{
  if (this->Count <= 0 || std::isnan(z))
  {
    return -1;
  }
  double x = (z - this->Begin) / this->Step - 0.5;
  x = std::min(std::max(x, -1.0), static_cast<double>(this->Count));
  int64_t k = static_cast<int64_t>(std::floor(x));
  while (k >= 0 && this->Depth(k) > z)
  {
    --k;
  }
  while (k + 1 < this->Count && this->Depth(k + 1) <= z)
  {
    ++k;
  }
  return std::min<int64_t>(k, this->Count - 1);
}

DepthSampling MakeDepthSampling(double zmin, double zmax, int samplesPerRay)
{
  DepthSampling ds;
  if (!(zmax > zmin) || samplesPerRay <= 0)
  {
    ds.Count = 0;
    return ds;
  }
  ds.Begin = zmin;
  ds.Count = samplesPerRay;
  ds.Step = (zmax - zmin) / samplesPerRay;
  return ds;
}
} // namespace hvr
