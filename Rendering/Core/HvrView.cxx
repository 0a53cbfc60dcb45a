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
  if (width <= 0 || height <= 0)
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
  this->Near = camera.Near;
  this->Far = camera.Far;
  if (!(this->Far > this->Near) || (!this->Ortho && !(this->Near > 0)))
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
  return (a / this->ScaleX + 1.0) * 0.5 * this->W;
}

double View::ScreenY(const double v[3]) const
{
  const double b = this->Ortho ? v[1] : v[1] / v[2];
  return (b / this->ScaleY + 1.0) * 0.5 * this->H;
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
  const double n = this->Near, f = this->Far;
  if (this->Ortho)
  {
    return n + (zndc + 1.0) * 0.5 * (f - n);
  }
  // Inverse of the OpenGL perspective depth mapping.
  return 2.0 * f * n / ((f + n) - zndc * (f - n));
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
