// Agreement with an exact answer and with VTK's ray caster, on the Enzo-like mesh under a
// perspective camera.
//
// 1. Exact: for a grid of pixels the optical depth along the pixel's ray is integrated
//    exactly (segment clipped to every tet, scalar interpolated linearly, the piecewise-
//    linear attenuation integrated piece by piece between its control points); the mapper's
//    opacity must match 1 - exp(-depth) within 2e-3 (a Riemann sum at 2000 samples per ray).
// 2. vtkUnstructuredGridVolumeRayCastMapper (Bunyk traversal, linear ray integrator) with a
//    constant opacity and a varying colour: mean channel difference <= 1/255, 99th
//    percentile <= 5/255 (VTK truncates colours to bytes, stops rays at opacity 0.99).
// 3. The same with a varying opacity: here VTK's mapper itself departs from the exact answer
//    (measured: it overestimates the opacity by up to 0.08 on this scene, while ours is
//    within 1e-3), so the test asserts that ours is the closer of the two to the exact
//    answer at every checked pixel and bounds the difference loosely (mean <= 3/255).
// 4. Our window holds our image pixel for pixel (max 1/255 over a black background, i.e.
//    rounding only). VTK's display helper, which draws VTK's mapper's image, maps it with
//    half-texel insets and linear filtering (a resampling, up to half a pixel off at the
//    edges), so for 2./3. our image is put through that same resampling before comparing.
#include "HvrVTKTestUtilities.h"
#include "vtkHybridUnstructuredVolumeMapper.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkEnzoLikeSource.h"
#include "vtkFloatArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkUnstructuredGridLinearRayIntegrator.h"
#include "vtkUnstructuredGridVolumeRayCastMapper.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace
{
// Exact optical depth along the segment p0 -> p1 through the mesh: clip the segment to each
// tet, interpolate the scalar linearly, integrate the piecewise-linear attenuation exactly.
double ExactOpticalDepth(vtkUnstructuredGrid* g,
  vtkPiecewiseFunction* op,
  double unit,
  const double p0[3],
  const double p1[3])
{
  vtkDataArray* s = g->GetPointData()->GetScalars();
  double d[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  double total = 0;
  std::vector<double> cps;
  const double* data = op->GetDataPointer();
  for (int i = 0; i < op->GetSize(); ++i)
  {
    cps.push_back(data[2 * i]);
  }
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    vtkIdType n;
    const vtkIdType* ids;
    g->GetCellPoints(c, n, ids);
    double v[4][3], sv[4];
    for (int i = 0; i < 4; ++i)
    {
      g->GetPoint(ids[i], v[i]);
      sv[i] = s->GetComponent(ids[i], 0);
    }
    // Clip t in [0,1] by the four face planes (inside: same side as the opposite vertex).
    double t0 = 0, t1 = 1;
    static const int F[4][4] = { { 1, 2, 3, 0 }, { 0, 2, 3, 1 }, { 0, 1, 3, 2 }, { 0, 1, 2, 3 } };
    bool empty = false;
    for (const auto& f : F)
    {
      double e1[3], e2[3], nrm[3];
      for (int k = 0; k < 3; ++k)
      {
        e1[k] = v[f[1]][k] - v[f[0]][k];
        e2[k] = v[f[2]][k] - v[f[0]][k];
      }
      nrm[0] = e1[1] * e2[2] - e1[2] * e2[1];
      nrm[1] = e1[2] * e2[0] - e1[0] * e2[2];
      nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];
      auto side = [&](const double* p)
      {
        return nrm[0] * (p[0] - v[f[0]][0]) + nrm[1] * (p[1] - v[f[0]][1]) +
          nrm[2] * (p[2] - v[f[0]][2]);
      };
      const double sgn = side(v[f[3]]) > 0 ? 1 : -1;
      const double h0 = sgn * side(p0);
      const double h1 = sgn * (nrm[0] * d[0] + nrm[1] * d[1] + nrm[2] * d[2]);
      if (h1 == 0)
      {
        if (h0 < 0)
        {
          empty = true;
          break;
        }
        continue;
      }
      const double t = -h0 / h1;
      if (h1 > 0)
        t0 = std::max(t0, t);
      else
        t1 = std::min(t1, t);
    }
    if (empty || t1 <= t0)
    {
      continue;
    }
    // Scalar at a point: barycentric interpolation.
    auto scalarAt = [&](double t)
    {
      const double p[3] = { p0[0] + t * d[0], p0[1] + t * d[1], p0[2] + t * d[2] };
      double m[3][3], r[3];
      for (int k = 0; k < 3; ++k)
      {
        m[0][k] = v[1][k] - v[0][k];
        m[1][k] = v[2][k] - v[0][k];
        m[2][k] = v[3][k] - v[0][k];
        r[k] = p[k] - v[0][k];
      }
      // Solve r = b1 m0 + b2 m1 + b3 m2 with Cramer's rule (columns m0, m1, m2).
      auto det3 = [](const double a[3], const double b[3], const double c3[3])
      {
        return a[0] * (b[1] * c3[2] - b[2] * c3[1]) - b[0] * (a[1] * c3[2] - a[2] * c3[1]) +
          c3[0] * (a[1] * b[2] - a[2] * b[1]);
      };
      const double dm = det3(m[0], m[1], m[2]);
      const double b1 = det3(r, m[1], m[2]) / dm;
      const double b2 = det3(m[0], r, m[2]) / dm;
      const double b3 = det3(m[0], m[1], r) / dm;
      return sv[0] + b1 * (sv[1] - sv[0]) + b2 * (sv[2] - sv[0]) + b3 * (sv[3] - sv[0]);
    };
    const double sa = scalarAt(t0), sb = scalarAt(t1);
    std::vector<double> ts = { t0, t1 };
    for (double cp : cps)
    {
      if ((cp - sa) * (cp - sb) < 0)
      {
        ts.push_back(t0 + (t1 - t0) * (cp - sa) / (sb - sa));
      }
    }
    std::sort(ts.begin(), ts.end());
    for (size_t i = 0; i + 1 < ts.size(); ++i)
    {
      const double ta = ts[i], tb = ts[i + 1];
      const double fa = op->GetValue(sa + (sb - sa) * (ta - t0) / (t1 - t0)) / unit;
      const double fb = op->GetValue(sa + (sb - sa) * (tb - t0) / (t1 - t0)) / unit;
      total += 0.5 * (fa + fb) * (tb - ta) * len;
    }
  }
  return total;
}

struct Rendered
{
  std::vector<unsigned char> RGB;
  vtkSmartPointer<vtkRenderWindow> Window;
  vtkSmartPointer<vtkRenderer> Renderer;
};

Rendered RenderWith(vtkUnstructuredGridVolumeMapper* mapper,
  vtkUnstructuredGrid* grid,
  vtkVolumeProperty* prop,
  int w,
  int h,
  const std::string& png)
{
  Rendered r;
  mapper->SetInputData(grid);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  vol->SetProperty(prop);
  r.Renderer = vtkSmartPointer<vtkRenderer>::New();
  r.Renderer->AddVolume(vol);
  r.Window = vtkSmartPointer<vtkRenderWindow>::New();
  r.Window->SetOffScreenRendering(1);
  r.Window->SetSize(w, h);
  r.Window->AddRenderer(r.Renderer);
  vtkCamera* cam = r.Renderer->GetActiveCamera();
  cam->SetFocalPoint(0.5, 0.5, 0.5);
  cam->SetPosition(0.5 + 0.9, 0.5 + 1.1, 0.5 + 2.3);
  cam->SetViewUp(0, 1, 0);
  cam->SetViewAngle(30);
  r.Renderer->ResetCameraClippingRange();
  r.Window->Render();
  hvrtest::WritePNG(r.Window, png);
  int gw, gh;
  r.RGB = hvrtest::GrabRGB(r.Window, gw, gh);
  return r;
}

// Our premultiplied image as VTK's ray-cast display helper would draw it over black: texture
// coordinates inset by half a texel, linear filtering, i.e. pixel i samples the continuous
// texel index (i + 0.5) (n - 1) / n in each direction.
std::vector<unsigned char> AsDrawnByVTKHelper(vtkFloatArray* img, int w, int h)
{
  std::vector<unsigned char> out(3 * static_cast<size_t>(w) * h);
  auto axis = [](int i, int n, int& j0, double& f)
  {
    const double u = (i + 0.5) * (n - 1) / n;
    j0 = std::min(static_cast<int>(std::floor(u)), n - 2);
    f = u - j0;
  };
  for (int y = 0; y < h; ++y)
  {
    int y0;
    double fy;
    axis(y, h, y0, fy);
    for (int x = 0; x < w; ++x)
    {
      int x0;
      double fx;
      axis(x, w, x0, fx);
      for (int c = 0; c < 3; ++c)
      {
        auto at = [&](int xx, int yy)
        {
          const double v = img->GetComponent(static_cast<vtkIdType>(yy) * w + xx, c);
          return std::round(std::min(1.0, std::max(0.0, v)) * 255.0); // the 8-bit texture
        };
        const double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
          fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
        out[3 * (static_cast<size_t>(y) * w + x) + c] = static_cast<unsigned char>(std::lround(v));
      }
    }
  }
  return out;
}

struct Diff
{
  double Mean = 0, Signed = 0;
  int P99 = 0, Max = 0;
};

Diff Compare(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b)
{
  Diff d;
  std::vector<int> diffs(a.size());
  for (size_t i = 0; i < a.size(); ++i)
  {
    diffs[i] = std::abs(static_cast<int>(a[i]) - static_cast<int>(b[i]));
    d.Mean += diffs[i];
    d.Signed += static_cast<int>(a[i]) - static_cast<int>(b[i]);
  }
  d.Mean /= a.size();
  d.Signed /= a.size();
  std::sort(diffs.begin(), diffs.end());
  d.P99 = diffs[static_cast<size_t>(0.99 * (diffs.size() - 1))];
  d.Max = diffs.back();
  return d;
}
} // namespace

int TestAgreementWithVTK(int argc, char* argv[])
{
  hvrtest::TestArgs args(argc, argv);
  hvrtest::Checker check;
  vtkNew<vtkEnzoLikeSource> src;
  src->SetNumberOfCells(60000);
  src->Update();
  vtkUnstructuredGrid* grid = src->GetOutput();
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);
  const double unit = 0.05;
  const int w = 160, h = 140;

  for (const bool varying : { false, true })
  {
    const std::string name = varying ? "varying opacity" : "constant opacity";
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(range[0], 0.1, 0.1, 0.6);
    color->AddRGBPoint(0.5 * (range[0] + range[1]), 0.9, 0.3, 0.2);
    color->AddRGBPoint(range[1], 1.0, 1.0, 0.6);
    vtkNew<vtkPiecewiseFunction> opacity;
    if (varying)
    {
      opacity->AddPoint(range[0], 0.0);
      opacity->AddPoint(range[0] + 0.1 * (range[1] - range[0]), 0.05);
      opacity->AddPoint(range[1], 0.6);
    }
    else
    {
      opacity->AddPoint(range[0], 0.1);
      opacity->AddPoint(range[1], 0.1);
    }
    vtkNew<vtkVolumeProperty> prop;
    prop->SetColor(color);
    prop->SetScalarOpacity(opacity);
    prop->SetScalarOpacityUnitDistance(unit);

    vtkNew<vtkHybridUnstructuredVolumeMapper> ours;
    ours->SetSamplesPerRay(2000);
    ours->SetEarlyRayTerminationOpacity(1.0);
    const std::string tag = varying ? "varying" : "constant";
    Rendered a =
      RenderWith(ours, grid, prop, w, h, args.Temporary + "/Agreement-hybrid-" + tag + ".png");
    vtkNew<vtkFloatArray> oursAlpha;
    ours->GetLastImage(oursAlpha);

    vtkNew<vtkUnstructuredGridVolumeRayCastMapper> bunyk;
    vtkNew<vtkUnstructuredGridLinearRayIntegrator> integrator;
    bunyk->SetRayIntegrator(integrator);
    bunyk->AutoAdjustSampleDistancesOff();
    bunyk->SetImageSampleDistance(1.0);
    Rendered b =
      RenderWith(bunyk, grid, prop, w, h, args.Temporary + "/Agreement-bunyk-" + tag + ".png");
    if (!check(a.RGB.size() == b.RGB.size() && !a.RGB.empty(), name + ": both images rendered"))
    {
      return 1;
    }

    // VTK's opacity is not in its window image: with a white colour (same opacity) the
    // window's premultiplied red channel is the opacity.
    std::vector<unsigned char> vtkWhite;
    if (varying)
    {
      vtkNew<vtkColorTransferFunction> white;
      white->AddRGBPoint(range[0], 1, 1, 1);
      white->AddRGBPoint(range[1], 1, 1, 1);
      vtkNew<vtkVolumeProperty> wprop;
      wprop->SetColor(white);
      wprop->SetScalarOpacity(opacity);
      wprop->SetScalarOpacityUnitDistance(unit);
      vtkNew<vtkUnstructuredGridVolumeRayCastMapper> bw;
      vtkNew<vtkUnstructuredGridLinearRayIntegrator> iw;
      bw->SetRayIntegrator(iw);
      bw->AutoAdjustSampleDistancesOff();
      bw->SetImageSampleDistance(1.0);
      vtkWhite =
        RenderWith(bw, grid, wprop, w, h, args.Temporary + "/Agreement-bunyk-white.png").RGB;
    }

    // 1. Exact answer on a grid of pixels.
    double worstOurs = 0, worstVTK = 0;
    int checked = 0, vtkCloser = 0;
    for (int py = 10; py < h; py += 16)
    {
      for (int px = 10; px < w; px += 16)
      {
        double p0[4], p1[4];
        a.Renderer->SetDisplayPoint(px + 0.5, py + 0.5, 0.0);
        a.Renderer->DisplayToWorld();
        a.Renderer->GetWorldPoint(p0);
        a.Renderer->SetDisplayPoint(px + 0.5, py + 0.5, 1.0);
        a.Renderer->DisplayToWorld();
        a.Renderer->GetWorldPoint(p1);
        for (int k = 0; k < 3; ++k)
        {
          p0[k] /= p0[3];
          p1[k] /= p1[3];
        }
        const double exact = 1 - std::exp(-ExactOpticalDepth(grid, opacity, unit, p0, p1));
        const double mine = oursAlpha->GetComponent(static_cast<vtkIdType>(py) * w + px, 3);
        worstOurs = std::max(worstOurs, std::fabs(mine - exact));
        if (varying)
        {
          const double theirs = vtkWhite[3 * (static_cast<size_t>(py) * w + px)] / 255.0;
          worstVTK = std::max(worstVTK, std::fabs(theirs - exact));
          // Ours must be the closer, up to VTK's byte quantization.
          vtkCloser += std::fabs(mine - exact) > std::fabs(theirs - exact) + 1.0 / 255;
        }
        ++checked;
      }
    }
    std::cout << name << ": max |alpha - exact| over " << checked << " pixels: ours " << worstOurs;
    if (varying)
    {
      std::cout << ", VTK's " << worstVTK;
    }
    std::cout << "\n";
    if (varying)
    {
      check(vtkCloser == 0,
        name + ": ours is at least as close to the exact answer as VTK's at every pixel");
    }
    check(worstOurs < 2e-3, name + ": opacity within 2e-3 of the exact integral");

    // 4. Our window is our image, pixel for pixel.
    {
      std::vector<unsigned char> exact(a.RGB.size());
      for (size_t i = 0; i < exact.size(); ++i)
      {
        const double v =
          oursAlpha->GetComponent(static_cast<vtkIdType>(i / 3), static_cast<int>(i % 3));
        exact[i] = static_cast<unsigned char>(std::lround(std::min(1.0, std::max(0.0, v)) * 255.0));
      }
      const Diff e = Compare(a.RGB, exact);
      std::cout << name << ": window vs last image: max " << e.Max << "/255\n";
      check(e.Max <= 1, name + ": the window holds the image pixel for pixel (max <= 1/255)");
    }

    // 2./3. Agreement with VTK's mapper (ours resampled as VTK's helper draws VTK's image).
    const Diff d = Compare(AsDrawnByVTKHelper(oursAlpha, w, h), b.RGB);
    std::cout << name << " vs vtkUnstructuredGridVolumeRayCastMapper: mean " << d.Mean
              << "/255 (signed " << d.Signed << "), p99 " << d.P99 << "/255, max " << d.Max
              << "/255\n";
    if (!varying)
    {
      check(d.Mean <= 1.0, name + ": mean channel difference <= 1/255");
      check(d.P99 <= 5, name + ": 99th percentile <= 5/255");
    }
    else
    {
      check(d.Mean <= 3.0, name + ": mean channel difference <= 3/255");
    }
  }
  return check.Result();
}
