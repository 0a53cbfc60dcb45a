// Opaque geometry inside the volume seen in perspective, over every pixel, in both integration
// modes: rays stop where the z-buffer says. Block [-1, 1]^2 x [-0.5, 0.5] of constant scalar,
// opacity a per unit distance u and colour c, an opaque sphere (radius 0.4) at its centre,
// the camera off the axes. The expected depth of every pixel comes from VTK, not from the
// mapper: the z-buffer value at the pixel centre through vtkRenderer::DisplayToWorld gives
// the surface point P, two DisplayToWorld points give the pixel's ray, and the ray enters the
// block at E (slab intersection); the closed form of a constant block is Beer-Lambert,
// alpha = 1 - exp(-a |P - E| / u) over the sphere and 1 - exp(-a |X - E| / u) elsewhere (X
// where the ray leaves the block), premultiplied colour c alpha. P is checked to lie on the
// sphere (within its tessellation), so the reference is tied to the geometry too.
// Tolerances on the mapper's float image (every channel of every pixel): exact mode 1e-4 (the
// mapper and the reference read the same 24-bit depth; what is left is float rounding of the
// depth limits, about 1e-7 in length; measured 2.4e-7), sampled mode 2e-3 (S = 2000 over a
// depth range of about 1.3: a run of samples is within one step, 6.5e-4 in depth and 7e-4
// along the ray, of the true length at each end, so alpha within 1.2 x 1.4e-3; measured
// 8.4e-4). The window is checked within 3/255 (8-bit framebuffer; measured 1/255).
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSphereSource.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace
{
const int W = 120, H = 100;
const double Lo[3] = { -1, -1, -0.5 }, Hi[3] = { 1, 1, 0.5 };
const double Radius = 0.4;
const double A = 0.6, U = 0.5; // opacity per unit distance U
const double Colour[3] = { 0.2, 0.4, 1.0 };

// World point of display point (x, y) at display depth z in [0, 1].
void DisplayToWorld(vtkRenderer* ren, double x, double y, double z, double world[3])
{
  ren->SetDisplayPoint(x, y, z);
  ren->DisplayToWorld();
  const double* p = ren->GetWorldPoint();
  for (int c = 0; c < 3; ++c)
  {
    world[c] = p[3] != 0 ? p[c] / p[3] : p[c];
  }
}

// Parameters [t0, t1] of ray o + t d inside the block (t0 > t1: it misses).
void ClipToBlock(const double o[3], const double d[3], double& t0, double& t1)
{
  t0 = 0;
  t1 = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 3; ++c)
  {
    if (d[c] == 0)
    {
      if (o[c] < Lo[c] || o[c] > Hi[c])
      {
        t0 = 1;
        t1 = 0;
      }
      continue;
    }
    double a = (Lo[c] - o[c]) / d[c], b = (Hi[c] - o[c]) / d[c];
    if (a > b)
    {
      std::swap(a, b);
    }
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
}

struct Expected
{
  std::vector<double> Alpha; ///< per pixel
  std::vector<char> OnSphere;
  int SpherePixels = 0;
  double WorstOffSphere = 0; ///< largest | |P| - r | of the z-buffer points
};

Expected ExpectedImage(vtkRenderer* ren, const std::vector<float>& zbuffer)
{
  Expected e;
  e.Alpha.assign(W * H, 0.0);
  e.OnSphere.assign(W * H, 0);
  for (int y = 0; y < H; ++y)
  {
    for (int x = 0; x < W; ++x)
    {
      const int p = y * W + x;
      double o[3], f[3], d[3];
      DisplayToWorld(ren, x + 0.5, y + 0.5, 0.0, o);
      DisplayToWorld(ren, x + 0.5, y + 0.5, 1.0, f);
      double len = 0;
      for (int c = 0; c < 3; ++c)
      {
        d[c] = f[c] - o[c];
        len += d[c] * d[c];
      }
      len = std::sqrt(len);
      for (double& v : d)
      {
        v /= len;
      }
      double t0, t1;
      ClipToBlock(o, d, t0, t1);
      if (!(t1 > t0))
      {
        continue;
      }
      double t = t1;
      if (zbuffer[p] < 1.f)
      {
        double s[3];
        DisplayToWorld(ren, x + 0.5, y + 0.5, zbuffer[p], s);
        const double r = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        e.WorstOffSphere = std::max(e.WorstOffSphere, std::fabs(r - Radius));
        double ts = 0;
        for (int c = 0; c < 3; ++c)
        {
          ts += (s[c] - o[c]) * d[c];
        }
        t = std::min(t, ts);
        e.OnSphere[p] = 1;
        ++e.SpherePixels;
      }
      e.Alpha[p] = 1 - std::exp(-A / U * std::max(0.0, t - t0));
    }
  }
  return e;
}
} // namespace

int TestOpaqueGeometryPerspective(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  auto grid = hvrtest::HexGrid(5, Lo, Hi, [](double, double, double) { return 0.5; });
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, Colour[0], Colour[1], Colour[2]);
  color->AddRGBPoint(1, Colour[0], Colour[1], Colour[2]);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, A);
  opacity->AddPoint(1, A);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(U);
  vtkNew<vtkHybridUnstructuredVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetSamplesPerRay(2000);
  mapper->SetEarlyRayTerminationOpacity(1.0);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);

  vtkNew<vtkSphereSource> sphere;
  sphere->SetRadius(Radius);
  sphere->SetThetaResolution(96);
  sphere->SetPhiResolution(96);
  vtkNew<vtkPolyDataMapper> sm;
  sm->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(sm);
  actor->GetProperty()->SetColor(1, 0, 0);
  actor->GetProperty()->SetAmbient(1.0);
  actor->GetProperty()->SetDiffuse(0.0);
  actor->GetProperty()->SetSpecular(0.0);

  vtkNew<vtkRenderer> ren;
  ren->AddActor(actor);
  ren->AddVolume(vol);
  ren->SetBackground(0, 0, 0);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(W, H);
  // No multisampling (8 samples by default here): with it the z-buffer read back holds one
  // sample's depth, not the pixel centre's (the points below came out up to 0.01 off the
  // sphere at its silhouette, 2.6e-4 without), and the silhouette's window pixels mix the
  // sphere's colour with the background's.
  win->SetMultiSamples(0);
  win->AddRenderer(ren);
  vtkCamera* cam = ren->GetActiveCamera();
  cam->SetPosition(0.5, 0.4, 2.6);
  cam->SetFocalPoint(0, 0, 0);
  cam->SetViewUp(0, 1, 0);
  cam->SetViewAngle(30);
  cam->SetClippingRange(1, 5);

  for (int mode :
    { vtkHybridUnstructuredVolumeMapper::SAMPLED, vtkHybridUnstructuredVolumeMapper::EXACT })
  {
    const bool exact = mode == vtkHybridUnstructuredVolumeMapper::EXACT;
    const std::string name = exact ? "exact" : "sampled";
    mapper->SetIntegrationMode(mode);
    win->Render();
    std::vector<float> zbuffer(W * H);
    win->GetZbufferData(0, 0, W - 1, H - 1, zbuffer.data());
    const Expected e = ExpectedImage(ren, zbuffer);
    std::cout << name << ": " << e.SpherePixels << " pixels over the sphere, z-buffer points "
              << e.WorstOffSphere << " off it at most\n";
    check(e.SpherePixels > 1500, name + ": the sphere covers many pixels");
    // Tessellation of 96 x 96: the facets are within r (1 - cos(pi / 95)) = 2.2e-4 inside.
    check(e.WorstOffSphere < 1e-3, name + ": the z-buffer points lie on the sphere");

    vtkNew<vtkFloatArray> img;
    mapper->GetLastImage(img);
    int w = 0, h = 0;
    const auto rgb = hvrtest::GrabRGB(win, w, h);
    if (!check(img->GetNumberOfTuples() == W * H && w == W && h == H, name + ": image sizes"))
    {
      return 1;
    }
    double worstOver = 0, worstBeside = 0;
    int worstWindow = 0;
    for (int p = 0; p < W * H; ++p)
    {
      const float* v = img->GetPointer(4 * p);
      const double ea = e.Alpha[p];
      double d = std::fabs(v[3] - ea);
      for (int c = 0; c < 3; ++c)
      {
        d = std::max(d, std::fabs(v[c] - Colour[c] * ea));
      }
      (e.OnSphere[p] ? worstOver : worstBeside) =
        std::max(e.OnSphere[p] ? worstOver : worstBeside, d);
      // The window: the volume's premultiplied colour over red (the sphere) or black.
      const double under[3] = { e.OnSphere[p] ? 1.0 : 0.0, 0.0, 0.0 };
      for (int c = 0; c < 3; ++c)
      {
        const double expect = 255 * (Colour[c] * ea + (1 - ea) * under[c]);
        worstWindow =
          std::max(worstWindow, static_cast<int>(std::lround(std::fabs(rgb[3 * p + c] - expect))));
      }
    }
    const double tol = exact ? 1e-4 : 2e-3;
    std::cout << name << ": max difference to Beer-Lambert over the sphere " << worstOver
              << ", beside it " << worstBeside << " (tolerance " << tol << "); window "
              << worstWindow << "/255\n";
    check(worstOver <= tol, name + ": rays stop at the opaque surface's depth");
    check(worstBeside <= tol, name + ": full thickness of the block beside the sphere");
    check(worstWindow <= 3, name + ": the window blends the volume over the geometry");
  }
  return check.Result();
}
