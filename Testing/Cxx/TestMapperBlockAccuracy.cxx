// Accuracy of the mapper against an exact answer: a block of constant colour and opacity,
// meshed as VTK hexahedra (split into tets by the mapper), must give 1 - exp(-a L / u) in
// every pixel, L being the length of the pixel's ray inside the block. The expected L is
// computed from VTK's own camera (vtkRenderer::DisplayToWorld), independently of the
// mapper's camera code. Tolerance 1e-3 on the premultiplied float image (the bound).
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <iostream>
#include <sstream>

namespace
{
const double A = 0.8, U = 0.5;            // scalar opacity and unit distance
const double RGB[3] = { 1.0, 0.5, 0.25 }; // constant colour

// Length inside [lo, hi] of the segment of the line p0 + t (p1 - p0), t in [0, 1].
double SegmentInBox(const double p0[3], const double p1[3], const double lo[3], const double hi[3])
{
  double t0 = 0, t1 = 1;
  for (int i = 0; i < 3; ++i)
  {
    const double d = p1[i] - p0[i];
    if (d == 0)
    {
      if (p0[i] < lo[i] || p0[i] > hi[i])
      {
        return 0;
      }
      continue;
    }
    double ta = (lo[i] - p0[i]) / d, tb = (hi[i] - p0[i]) / d;
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t1 <= t0)
  {
    return 0;
  }
  const double len = std::sqrt((p1[0] - p0[0]) * (p1[0] - p0[0]) +
    (p1[1] - p0[1]) * (p1[1] - p0[1]) + (p1[2] - p0[2]) * (p1[2] - p0[2]));
  return (t1 - t0) * len;
}

// Renders the block and returns the worst |alpha - expected| and |colour - expected|.
double Check(vtkUnstructuredGrid* grid,
  const double lo[3],
  const double hi[3],
  vtkCamera* setup,
  int samples,
  int width,
  int height,
  const char* what)
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, RGB[0], RGB[1], RGB[2]);
  color->AddRGBPoint(1.0, RGB[0], RGB[1], RGB[2]);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, A);
  opacity->AddPoint(1.0, A);
  vtkNew<vtkVolumeProperty> prop;
  prop->SetColor(color);
  prop->SetScalarOpacity(opacity);
  prop->SetScalarOpacityUnitDistance(U);
  vtkNew<vtkHybridUnstructuredVolumeMapper> mapper;
  mapper->SetInputData(grid);
  mapper->SetSamplesPerRay(samples);
  mapper->SetEarlyRayTerminationOpacity(1.0);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(vol);
  vtkNew<vtkRenderWindow> win;
  win->SetOffScreenRendering(1);
  win->SetSize(width, height);
  win->AddRenderer(ren);
  ren->GetActiveCamera()->DeepCopy(setup);
  win->Render();

  vtkNew<vtkFloatArray> img;
  mapper->GetLastImage(img);
  if (img->GetNumberOfTuples() != static_cast<vtkIdType>(width) * height)
  {
    std::cout << what << ": no image\n";
    return 1.0;
  }
  double worst = 0;
  double near[4], far[4];
  for (int py = 0; py < height; ++py)
  {
    for (int px = 0; px < width; ++px)
    {
      ren->SetDisplayPoint(px + 0.5, py + 0.5, 0.0);
      ren->DisplayToWorld();
      ren->GetWorldPoint(near);
      ren->SetDisplayPoint(px + 0.5, py + 0.5, 1.0);
      ren->DisplayToWorld();
      ren->GetWorldPoint(far);
      for (int k = 0; k < 3; ++k)
      {
        near[k] /= near[3];
        far[k] /= far[3];
      }
      const double L = SegmentInBox(near, far, lo, hi);
      const double alpha = 1 - std::exp(-A / U * L);
      const float* p = img->GetPointer(4 * (static_cast<vtkIdType>(py) * width + px));
      worst = std::max(worst, std::fabs(p[3] - alpha));
      for (int c = 0; c < 3; ++c)
      {
        worst = std::max(worst, std::fabs(p[c] - RGB[c] * alpha));
      }
    }
  }
  std::cout << what << ": max |pixel - (1 - exp(-a L / u))| = " << worst << " at S = " << samples
            << "\n";
  return worst;
}
} // namespace

int TestMapperBlockAccuracy(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;

  // Orthographic along z, pixel centres on internal faces and samples on internal depths
  // (the geometry of the core test Sampler.EverySampleOfAnAlignedHexBlockIsTakenExactlyOnce).
  const double H = 49.0 / 128.0;
  const double lo[3] = { -2 * H, -2 * H, 0 }, hi[3] = { 2 * H, 2 * H, 4 * H };
  auto block = hvrtest::HexGrid(4, lo, hi, [](double, double, double) { return 0.5; });
  vtkNew<vtkCamera> ortho;
  ortho->SetPosition(0, 0, -2);
  ortho->SetFocalPoint(0, 0, 0);
  ortho->SetViewUp(0, 1, 0);
  ortho->ParallelProjectionOn();
  ortho->SetParallelScale(1.0);
  ortho->SetClippingRange(0.5, 10);
  // For a homogeneous block seen along an axis the answer is exact for every S.
  for (int S : { 7, 98, 1000 })
  {
    std::ostringstream w;
    w << "orthographic, S=" << S;
    check(
      Check(block, lo, hi, ortho, S, 128, 128, w.str().c_str()) < 1e-3, w.str() + " within 1e-3");
  }

  // Perspective, off-axis box.
  const double plo[3] = { -0.7, -0.6, 2 }, phi[3] = { 0.5, 0.55, 3.2 };
  auto pblock = hvrtest::HexGrid(6, plo, phi, [](double, double, double) { return 0.5; });
  vtkNew<vtkCamera> persp;
  persp->SetPosition(0.05, -0.03, 0);
  persp->SetFocalPoint(0, 0, 1);
  persp->SetViewUp(0, 1, 0);
  persp->SetViewAngle(40);
  persp->SetClippingRange(0.1, 100);
  check(
    Check(pblock, plo, phi, persp, 4000, 64, 48, "perspective") < 1e-3, "perspective within 1e-3");

  // Camera inside the block: rays start at the near plane.
  const double ilo[3] = { -1, -1.1, -1 }, ihi[3] = { 1.2, 1, 1.3 };
  auto iblock = hvrtest::HexGrid(6, ilo, ihi, [](double, double, double) { return 0.5; });
  vtkNew<vtkCamera> inside;
  inside->SetPosition(0.1, 0.05, 0);
  inside->SetFocalPoint(0.3, 0.2, 1);
  inside->SetViewUp(0, 1, 0);
  inside->SetViewAngle(60);
  inside->SetClippingRange(0.05, 100);
  check(Check(iblock, ilo, ihi, inside, 4000, 64, 48, "camera inside") < 1e-3,
    "camera inside the block within 1e-3");
  return check.Result();
}
