// Why VTK's "correct" unstructured-grid integrators (linear, partial pre-integration) come out
// brighter than our emission-absorption convention, asserted on one tetrahedron and one ray
// (docs/VTK-INTEGRATORS.md; the same scene as scripts/one_tet_integrators.py).
//
// Scene: tet (1.5,0.3,-1) (-1.5,0.3,-1) (0.3,-1.5,1) (0.3,1.5,1), point scalar s = (z+1)/2,
// orthographic camera down -z at the origin, parallel scale 0.02 on 51x51 pixels (every pixel
// near the centre sees the same ray): the centre ray x = y = 0 enters at s = 5/6 and leaves at
// s = 1/6 after a world length of 4/3. Colour (RGB space) c(s) = (s, 0.5, 1-s), unit
// distance u = 0.5.
//
// (a) our convention: C = integral c(s) tau(s) exp(-integral tau) dt, tau = a(s)/u, integrated
//     here by brute force (1e5 midpoint steps).
// (b) VTK's linear integrator: the same integral over c and a interpolated linearly between
//     the knots {colour-function points} + {first opacity point} + {data range ends}: its
//     loop over the opacity function's points stops after the first point, so the opacity's
//     other points are lost unless the colour function has a point there too. (Its closed form
//     per piece, Moreland & Angel's c_f (1 - Psi) + c_b (Psi - zeta), is exact for linear c and
//     tau, so (b) is the integral over the interpolants.)
// (h) VTK's homogeneous integrator: c(x) (1 - exp(-a(x) L / u)) with x the entry scalar
//     rounded down to its 1024-entry table.
//
// Checks, per opacity set-up:
//  - linear (a = 0.2 + 0.6 s, points where the colour has its points): (a) = (b); VTK's linear
//    pixel is (a).
//  - kink (a = 0 up to s = 0.5, then up to 0.8 at s = 1): VTK's linear and partial
//    pre-integration pixels (Bunyk and ZSweep) are (b), which is brighter than (a) by more
//    than 40/255 in every channel; the homogeneous pixel is (h); ours is (a).
//  - kink+knot (the same, plus a colour point at s = 0.5 with the colour it has there): VTK's
//    linear pixel is (a) again.
// Tolerances: VTK's mappers store bytes by truncation, so a VTK pixel must lie within 1 of
// 255 C - 0.5 (+-0.5 truncation, +-0.5 for VTK's float arithmetic and the display helper's
// resampling, which is flat here). Ours: the float image at the centre within 0.5/255 of (a);
// with 4096 samples over the tet's depth range (2) the sample spacing is 4.9e-4 and the
// Riemann sum's error is about c tau dl / 2 at each face, below 0.1/255.
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkCellType.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridHomogeneousRayIntegrator.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridPartialPreIntegration.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkUnstructuredGridVolumeZSweepMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <set>
#include <sstream>
#include <vector>

namespace
{
const double SFront = 5.0 / 6.0, SBack = 1.0 / 6.0, RayLength = 4.0 / 3.0, Unit = 0.5;
const int Size = 51;

using RGB = std::array<double, 3>;
struct Point
{
  double X;
  std::vector<double> V; // r, g, b for colour points; a for opacity points
};
using Function = std::vector<Point>;

// Linear interpolation through the points (clamped at the ends), component k.
double Interp(const Function& f, double x, int k)
{
  if (x <= f.front().X)
  {
    return f.front().V[k];
  }
  for (size_t i = 1; i < f.size(); ++i)
  {
    if (x <= f[i].X)
    {
      const double w = (x - f[i - 1].X) / (f[i].X - f[i - 1].X);
      return (1 - w) * f[i - 1].V[k] + w * f[i].V[k];
    }
  }
  return f.back().V[k];
}

// Brute-force emission-absorption integral along the centre ray, front to back (midpoint rule).
RGB Integrate(const std::function<RGB(double)>& color, const std::function<double(double)>& tau)
{
  const int steps = 100000;
  const double dt = RayLength / steps;
  RGB out = { 0, 0, 0 };
  double depth = 0;
  for (int i = 0; i < steps; ++i)
  {
    const double s = SFront + (SBack - SFront) * (i + 0.5) / steps;
    const double t = tau(s);
    const double w = t * std::exp(-(depth + 0.5 * t * dt)) * dt;
    const RGB c = color(s);
    for (int k = 0; k < 3; ++k)
    {
      out[k] += c[k] * w;
    }
    depth += t * dt;
  }
  return out;
}

// (a) The documented convention with the transfer functions as given.
RGB Convention(const Function& color, const Function& opacity)
{
  return Integrate(
    [&](double s) {
      return RGB{ Interp(color, s, 0), Interp(color, s, 1), Interp(color, s, 2) };
    },
    [&](double s) { return Interp(opacity, s, 0) / Unit; });
}

// (b) VTK's linear integrator: the same integral over the colour and opacity interpolated
// between VTK's knots.
RGB VTKLinearFormula(const Function& color, const Function& opacity, const double range[2])
{
  std::set<double> xs;
  for (const Point& p : color)
  {
    xs.insert(p.X);
  }
  xs.insert(opacity.front().X); // only the first opacity point
  xs.insert(range[0]);
  xs.insert(range[1]);
  Function knotColor, knotTau;
  for (double x : xs)
  {
    knotColor.push_back({ x, { Interp(color, x, 0), Interp(color, x, 1), Interp(color, x, 2) } });
    knotTau.push_back({ x, { Interp(opacity, x, 0) / Unit } });
  }
  return Integrate(
    [&](double s) {
      return RGB{ Interp(knotColor, s, 0), Interp(knotColor, s, 1), Interp(knotColor, s, 2) };
    },
    [&](double s) { return Interp(knotTau, s, 0); });
}

// (h) VTK's homogeneous integrator: one segment, constant at the entry scalar's table entry.
RGB HomogeneousFormula(const Function& color, const Function& opacity, const double range[2])
{
  const int n = 1024;
  const int i = std::min(static_cast<int>(n * (SFront - range[0]) / (range[1] - range[0])), n - 1);
  const double x = range[0] + i * (range[1] - range[0]) / (n - 1);
  const double alpha = 1 - std::exp(-Interp(opacity, x, 0) / Unit * RayLength);
  return RGB{
    Interp(color, x, 0) * alpha, Interp(color, x, 1) * alpha, Interp(color, x, 2) * alpha
  };
}

vtkSmartPointer<vtkVolumeProperty> MakeProperty(const Function& color, const Function& opacity)
{
  vtkNew<vtkColorTransferFunction> c; // RGB colour space, VTK's default
  for (const Point& p : color)
  {
    c->AddRGBPoint(p.X, p.V[0], p.V[1], p.V[2]);
  }
  vtkNew<vtkPiecewiseFunction> o;
  for (const Point& p : opacity)
  {
    o->AddPoint(p.X, p.V[0]);
  }
  auto prop = vtkSmartPointer<vtkVolumeProperty>::New();
  prop->SetColor(c);
  prop->SetScalarOpacity(o);
  prop->SetScalarOpacityUnitDistance(Unit);
  return prop;
}

// Renders and returns the centre pixel (bytes).
std::array<int, 3> CentrePixel(vtkUnstructuredGridVolumeMapper* mapper,
  vtkUnstructuredGrid* grid,
  vtkVolumeProperty* prop,
  const std::string& png)
{
  mapper->SetInputData(grid);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  vtkNew<vtkRenderer> ren;
  ren->SetBackground(0, 0, 0);
  ren->AddVolume(vol);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(Size, Size);
  win->AddRenderer(ren);
  vtkCamera* cam = ren->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetParallelScale(0.02);
  cam->SetFocalPoint(0, 0, 0);
  cam->SetPosition(0, 0, 10);
  cam->SetViewUp(0, 1, 0);
  ren->ResetCameraClippingRange();
  win->Render();
  hvrtest::WritePNG(win, png);
  int w, h;
  const std::vector<unsigned char> rgb = hvrtest::GrabRGB(win, w, h);
  const size_t i = 3 * (static_cast<size_t>(h / 2) * w + w / 2);
  return { rgb[i], rgb[i + 1], rgb[i + 2] };
}

std::string Str(const RGB& c)
{
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", 255 * c[0], 255 * c[1], 255 * c[2]);
  return buf;
}

std::string Str(const std::array<int, 3>& p)
{
  std::ostringstream os;
  os << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return os.str();
}

// A VTK pixel (bytes, truncated) matches C within 1 of 255 C - 0.5.
bool VTKPixelIs(const std::array<int, 3>& p, const RGB& c)
{
  for (int k = 0; k < 3; ++k)
  {
    if (std::fabs(p[k] - (255 * c[k] - 0.5)) > 1.0)
    {
      return false;
    }
  }
  return true;
}
} // namespace

int TestVTKIntegratorConventions(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;

  // The tet, positively oriented (ZSweep draws nothing for a negatively oriented one).
  const double v[4][3] = { { 1.5, 0.3, -1 }, { -1.5, 0.3, -1 }, { 0.3, -1.5, 1 }, { 0.3, 1.5, 1 } };
  vtkNew<vtkPoints> pts;
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  for (const auto& p : v)
  {
    pts->InsertNextPoint(p);
    s->InsertNextValue(static_cast<float>((p[2] + 1) / 2));
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(pts);
  const vtkIdType ids[4] = { 0, 1, 2, 3 };
  grid->InsertNextCell(VTK_TETRA, 4, ids);
  grid->GetPointData()->SetScalars(s);
  double range[2];
  s->GetRange(range);

  const Function color = { { 0, { 0, 0.5, 1 } }, { 1, { 1, 0.5, 0 } } };
  const Function colorKnot = {
    { 0, { 0, 0.5, 1 } }, { 0.5, { 0.5, 0.5, 0.5 } }, { 1, { 1, 0.5, 0 } }
  };
  const Function linear = { { 0, { 0.2 } }, { 1, { 0.8 } } };
  const Function kink = { { 0, { 0.0 } }, { 0.5, { 0.0 } }, { 1, { 0.8 } } };
  const std::string tmp = args.Temporary + "/VTKIntegratorConventions-";

  auto bunyk = [](vtkUnstructuredGridVolumeRayIntegrator* integrator)
  {
    auto m = vtkSmartPointer<vtkUnstructuredGridVolumeRayCastMapper>::New();
    m->SetRayIntegrator(integrator);
    m->AutoAdjustSampleDistancesOff();
    m->SetImageSampleDistance(1.0);
    return m;
  };

  // 1. Linear opacity whose points are colour points too: VTK's linear integrator is exact.
  {
    const RGB a = Convention(color, linear);
    const RGB b = VTKLinearFormula(color, linear, range);
    vtkNew<vtkUnstructuredGridLinearRayIntegrator> li;
    const auto px = CentrePixel(bunyk(li), grid, MakeProperty(color, linear), tmp + "linear.png");
    std::cout << "linear opacity: (a) " << Str(a) << ", (b) " << Str(b) << ", Bunyk+linear "
              << Str(px) << "\n";
    check(std::fabs(a[0] - b[0]) + std::fabs(a[1] - b[1]) + std::fabs(a[2] - b[2]) < 1e-9,
      "linear opacity: (b) = (a) when every opacity point is a colour point");
    check(VTKPixelIs(px, a), "linear opacity: Bunyk + linear integrator gives (a)");
  }

  // 2. The kink: VTK interpolates the opacity straight from s = 0 to s = 1.
  {
    const RGB a = Convention(color, kink);
    const RGB b = VTKLinearFormula(color, kink, range);
    const RGB h = HomogeneousFormula(color, kink, range);
    auto prop = MakeProperty(color, kink);
    vtkNew<vtkUnstructuredGridLinearRayIntegrator> li;
    vtkNew<vtkUnstructuredGridPartialPreIntegration> ppi;
    vtkNew<vtkUnstructuredGridHomogeneousRayIntegrator> hi;
    const auto pxLinear = CentrePixel(bunyk(li), grid, prop, tmp + "kink-bunyk-linear.png");
    const auto pxPartial = CentrePixel(bunyk(ppi), grid, prop, tmp + "kink-bunyk-partial.png");
    const auto pxHomog = CentrePixel(bunyk(hi), grid, prop, tmp + "kink-bunyk-homogeneous.png");
    vtkNew<vtkUnstructuredGridVolumeZSweepMapper> zsweep;
    vtkNew<vtkUnstructuredGridLinearRayIntegrator> zli;
    zsweep->SetRayIntegrator(zli);
    zsweep->AutoAdjustSampleDistancesOff();
    zsweep->SetImageSampleDistance(1.0);
    const auto pxZSweep = CentrePixel(zsweep, grid, prop, tmp + "kink-zsweep-linear.png");

    vtkNew<vtkHybridUnstructuredVolumeMapper> ours;
    ours->SetSamplesPerRay(4096);
    ours->SetEarlyRayTerminationOpacity(1.0);
    const auto pxOurs = CentrePixel(ours, grid, prop, tmp + "kink-hybrid.png");
    vtkNew<vtkFloatArray> img;
    ours->GetLastImage(img);
    const vtkIdType centre = static_cast<vtkIdType>(Size / 2) * Size + Size / 2;
    const RGB mine = {
      img->GetComponent(centre, 0), img->GetComponent(centre, 1), img->GetComponent(centre, 2)
    };

    std::cout << "kink opacity: (a) " << Str(a) << ", (b) " << Str(b) << ", (h) " << Str(h)
              << "\n  Bunyk+linear " << Str(pxLinear) << ", Bunyk+partial pre-integration "
              << Str(pxPartial) << ", ZSweep+linear " << Str(pxZSweep) << ", Bunyk+homogeneous "
              << Str(pxHomog) << "\n  ours " << Str(mine) << " (window " << Str(pxOurs) << ")\n";
    check(VTKPixelIs(pxLinear, b), "kink: Bunyk + linear integrator gives (b)");
    check(VTKPixelIs(pxPartial, b), "kink: Bunyk + partial pre-integration gives (b)");
    check(VTKPixelIs(pxZSweep, b), "kink: ZSweep + linear integrator gives (b)");
    check(VTKPixelIs(pxHomog, h), "kink: Bunyk + homogeneous integrator gives (h)");
    bool brighter = true;
    for (int k = 0; k < 3; ++k)
    {
      brighter = brighter && 255 * (b[k] - a[k]) > 40;
    }
    check(brighter, "kink: (b) is brighter than (a) by more than 40/255 in every channel");
    bool oursExact = true;
    for (int k = 0; k < 3; ++k)
    {
      oursExact = oursExact && std::fabs(mine[k] - a[k]) < 0.5 / 255 &&
        std::abs(pxOurs[k] - 255 * a[k]) <= 1.0;
    }
    check(oursExact, "kink: our mapper gives (a) within 0.5/255 (window within 1/255)");
  }

  // 3. The kink with a colour point at s = 0.5 (same colours): VTK's linear integrator is (a).
  {
    const RGB a = Convention(colorKnot, kink);
    const RGB a0 = Convention(color, kink);
    vtkNew<vtkUnstructuredGridLinearRayIntegrator> li;
    const auto px =
      CentrePixel(bunyk(li), grid, MakeProperty(colorKnot, kink), tmp + "kink-knot.png");
    std::cout << "kink opacity + colour point at 0.5: (a) " << Str(a) << ", Bunyk+linear "
              << Str(px) << "\n";
    check(std::fabs(a[0] - a0[0]) + std::fabs(a[1] - a0[1]) + std::fabs(a[2] - a0[2]) < 1e-9,
      "kink+knot: the extra colour point leaves the colour map (and (a)) unchanged");
    check(VTKPixelIs(px, a), "kink+knot: Bunyk + linear integrator gives (a)");
  }
  return check.Result();
}
