// The exact integration mode (Integration::Exact) through the whole frame, against answers
// that do not use it: an independent brute-force integrator (its own rays, ray/tet
// intersection, barycentric interpolation and transfer-function evaluation, 10^5 midpoint
// steps, double precision), Beer-Lambert for a constant block, a closed form for a linear
// ramp through one tetrahedron, and the sampled mode's convergence to it as the samples per
// ray grow. The piece integral itself is tested in TestExactIntegral.cxx; the ray kernel
// IntegrateRay at its extremes at the end of this file; the split over ranks in
// TestDistributed.cxx (Distributed.ExactMode...).
#include "HvrExactKernel.h"
#include "HvrFrame.h"
#include "HvrTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace
{
// ---- The brute force's own transfer function: control points, piecewise linear in the
// scalar, constant beyond the ends (the convention of HvrTransferFunction.h: opacity a in
// [0, 1] per unit distance u, tau = a / u).
struct Node
{
  double X, R, G, B, A;
};

// Several points, two of them steep ramps (0 -> 0.8 over 0.02, 0.3 -> 1 over 0.01), over the
// scalar range [0.1, 0.9] of Field().
const std::vector<Node> kNodes = { { 0.0, 0.1, 0.2, 0.9, 0.0 },
  { 0.3, 0.2, 0.8, 0.3, 0.0 },
  { 0.32, 0.9, 0.9, 0.1, 0.8 },
  { 0.5, 0.8, 0.4, 0.2, 0.3 },
  { 0.6, 0.3, 0.3, 0.7, 0.3 },
  { 0.61, 1.0, 0.1, 0.1, 1.0 },
  { 0.8, 0.5, 0.5, 0.5, 0.1 },
  { 1.0, 0.9, 0.9, 0.9, 0.6 } };
constexpr double kUnit = 0.7;

void EvaluateNodes(const std::vector<Node>& nodes, double unit, double s, double out[4])
{
  const Node* lo = &nodes.front();
  const Node* hi = &nodes.front();
  double f = 0;
  if (s >= nodes.back().X)
  {
    lo = hi = &nodes.back();
  }
  else if (s > nodes.front().X)
  {
    size_t i = 1;
    while (nodes[i].X <= s)
    {
      ++i;
    }
    lo = &nodes[i - 1];
    hi = &nodes[i];
    f = (s - lo->X) / (hi->X - lo->X);
  }
  out[0] = lo->R + f * (hi->R - lo->R);
  out[1] = lo->G + f * (hi->G - lo->G);
  out[2] = lo->B + f * (hi->B - lo->B);
  out[3] = (lo->A + f * (hi->A - lo->A)) / unit;
}

// The renderer's transfer function of the same nodes: a table for the sampled mode and the
// culling, and the nodes themselves as the exact mode's model.
hvr::TransferFunction RendererTF(const std::vector<Node>& nodes, double unit, bool model)
{
  const int n = 1001;
  std::vector<float> rgb(3 * n), op(n);
  const double lo = nodes.front().X, hi = nodes.back().X;
  for (int i = 0; i < n; ++i)
  {
    double v[4];
    EvaluateNodes(nodes, unit, lo + (hi - lo) * i / (n - 1), v);
    for (int c = 0; c < 3; ++c)
    {
      rgb[3 * i + c] = static_cast<float>(v[c]);
    }
    op[i] = static_cast<float>(v[3] * unit);
  }
  hvr::TransferFunction tf;
  EXPECT_TRUE(tf.Set(lo, hi, rgb, op, unit));
  if (model)
  {
    std::vector<double> x, rgba;
    for (const Node& p : nodes)
    {
      x.push_back(p.X);
      rgba.insert(rgba.end(), { p.R, p.G, p.B, p.A });
    }
    EXPECT_TRUE(tf.SetModel(x, rgba));
  }
  return tf;
}

double Field(double x, double y, double z)
{
  return 0.5 + 0.4 * std::sin(5 * x + 0.3) * std::cos(4 * y) * std::sin(3 * z + 1);
}

// ---- Geometry, without hvr::View: the pixel's ray from the camera, p(z) = O + z D with z
// the view depth (the convention of HvrView.h: right = dir x up, pixel centres at
// ndc = 2 (p + 0.5) / size - 1).
struct Ray
{
  double O[3], D[3];
};

void Cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void Normalize(double a[3])
{
  const double n = std::sqrt(Dot(a, a));
  for (int i = 0; i < 3; ++i)
  {
    a[i] /= n;
  }
}

Ray PixelRay(const hvr::Camera& cam, int w, int h, int px, int py)
{
  double dir[3], right[3], up[3];
  for (int i = 0; i < 3; ++i)
  {
    dir[i] = cam.FocalPoint[i] - cam.Position[i];
  }
  Normalize(dir);
  Cross(dir, cam.ViewUp, right);
  Normalize(right);
  Cross(right, dir, up);
  const double sy =
    cam.Parallel ? cam.ParallelScale : std::tan(cam.ViewAngle * 3.14159265358979323846 / 360);
  const double sx = sy * w / h;
  const double nx = (2.0 * px + 1) / w - 1, ny = (2.0 * py + 1) / h - 1;
  Ray r;
  for (int i = 0; i < 3; ++i)
  {
    const double side = nx * sx * right[i] + ny * sy * up[i];
    r.O[i] = cam.Position[i] + (cam.Parallel ? side : 0.0);
    r.D[i] = dir[i] + (cam.Parallel ? 0.0 : side);
  }
  return r;
}

// A tetrahedron prepared for the brute force: vertices, scalars, and the inverse of the
// edge matrix for barycentric coordinates.
struct Tet
{
  double V[4][3];
  double S[4];
  double Inv[3][3]; // rows: the barycentric coordinates 1..3 of p - V[0]
};

std::vector<Tet> PrepareTets(const hvrtest::OwnedMesh& m)
{
  std::vector<Tet> tets(m.Tets.size() / 4);
  for (size_t t = 0; t < tets.size(); ++t)
  {
    Tet& q = tets[t];
    for (int k = 0; k < 4; ++k)
    {
      const int64_t id = m.Tets[4 * t + k];
      for (int c = 0; c < 3; ++c)
      {
        q.V[k][c] = m.Points[3 * id + c];
      }
      q.S[k] = m.Scalars[id];
    }
    // Columns e_k = V[k] - V[0]; the inverse by cofactors (rows: e2 x e3, e3 x e1, e1 x e2
    // over the determinant).
    double e[3][3];
    for (int k = 0; k < 3; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        e[k][c] = q.V[k + 1][c] - q.V[0][c];
      }
    }
    Cross(e[1], e[2], q.Inv[0]);
    Cross(e[2], e[0], q.Inv[1]);
    Cross(e[0], e[1], q.Inv[2]);
    const double det = Dot(e[0], q.Inv[0]);
    for (auto& row : q.Inv)
    {
      for (double& v : row)
      {
        v /= det;
      }
    }
  }
  return tets;
}

// The ray's depth interval inside the tetrahedron: each face's plane, oriented towards the
// opposite vertex, keeps the half line where the ray is on the inner side.
bool ClipRayToTet(const Ray& r, const Tet& q, double& z0, double& z1)
{
  for (int f = 0; f < 4; ++f)
  {
    const double* a = q.V[(f + 1) % 4];
    const double* b = q.V[(f + 2) % 4];
    const double* c = q.V[(f + 3) % 4];
    double ab[3], ac[3], n[3], ap[3], ao[3];
    for (int i = 0; i < 3; ++i)
    {
      ab[i] = b[i] - a[i];
      ac[i] = c[i] - a[i];
      ap[i] = q.V[f][i] - a[i];
      ao[i] = r.O[i] - a[i];
    }
    Cross(ab, ac, n);
    if (Dot(n, ap) < 0)
    {
      for (double& v : n)
      {
        v = -v;
      }
    }
    const double g0 = Dot(n, ao), g1 = Dot(n, r.D); // g0 + z g1 >= 0 inside
    if (g1 == 0)
    {
      if (g0 < 0)
      {
        return false;
      }
    }
    else if (g1 > 0)
    {
      z0 = std::max(z0, -g0 / g1);
    }
    else
    {
      z1 = std::min(z1, -g0 / g1);
    }
  }
  return z0 < z1;
}

double Interpolate(const Tet& q, const double p[3])
{
  const double d[3] = { p[0] - q.V[0][0], p[1] - q.V[0][1], p[2] - q.V[0][2] };
  const double l1 = Dot(q.Inv[0], d), l2 = Dot(q.Inv[1], d), l3 = Dot(q.Inv[2], d);
  return (1 - l1 - l2 - l3) * q.S[0] + l1 * q.S[1] + l2 * q.S[2] + l3 * q.S[3];
}

struct Hit
{
  double Z0, Z1;
  const Tet* T;
};

// Every tet the ray meets between the near and far depths, in depth order.
std::vector<Hit> RayHits(const std::vector<Tet>& tets, const Ray& r, double nearZ, double farZ)
{
  std::vector<Hit> hits;
  for (const Tet& q : tets)
  {
    double z0 = nearZ, z1 = farZ;
    if (ClipRayToTet(r, q, z0, z1))
    {
      hits.push_back({ z0, z1, &q });
    }
  }
  std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.Z0 < b.Z0; });
  return hits;
}

// Front-to-back emission-absorption along the ray over the hits' depth range with `steps`
// midpoint steps: each step holds the colour and attenuation of its midpoint, and
// contributes T c (1 - exp(-tau h)). On a convex mesh the range has no gap, so the only
// discontinuities of tau sit on the step grid's ends and the rule is of second order (the
// transfer function's kinks and the cells' faces only bend the integrand).
void BruteForcePixel(const std::vector<Hit>& hits,
  const Ray& r,
  const std::vector<Node>& nodes,
  double unit,
  int steps,
  double rgba[4])
{
  double T = 1, C[3] = { 0, 0, 0 };
  if (!hits.empty())
  {
    double zmin = hits.front().Z0, zmax = hits.front().Z1;
    for (const Hit& h : hits)
    {
      zmax = std::max(zmax, h.Z1);
    }
    const double h = (zmax - zmin) / steps;
    const double len = h * std::sqrt(Dot(r.D, r.D));
    size_t j = 0;
    for (int i = 0; i < steps; ++i)
    {
      const double z = zmin + (i + 0.5) * h;
      while (j < hits.size() && z > hits[j].Z1)
      {
        ++j;
      }
      if (j == hits.size() || z < hits[j].Z0)
      {
        continue; // a gap between cells: nothing there
      }
      const double p[3] = { r.O[0] + z * r.D[0], r.O[1] + z * r.D[1], r.O[2] + z * r.D[2] };
      double v[4];
      EvaluateNodes(nodes, unit, Interpolate(*hits[j].T, p), v);
      const double alpha = -std::expm1(-v[3] * len);
      for (int c = 0; c < 3; ++c)
      {
        C[c] += T * alpha * v[c];
      }
      T -= T * alpha;
    }
  }
  rgba[0] = C[0];
  rgba[1] = C[1];
  rgba[2] = C[2];
  rgba[3] = 1 - T;
}

hvrtest::OwnedMesh TestMesh()
{
  // 6^3 hexahedra of the unit cube, 12 tets each: 2592 tets (shuffled point ids).
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 1, 1, 1 };
  return hvrtest::HexBlock(6, lo, hi, Field, true, 3);
}

hvr::SamplerOptions Options(hvr::Integration mode, int samples)
{
  hvr::SamplerOptions o;
  o.Integration = mode;
  o.SamplesPerRay = samples;
  o.TerminationOpacity = 2.f; // no early termination: the whole integral is compared
  o.TileSize = 16;
  return o;
}

struct Scene
{
  const char* Name;
  hvr::Camera Cam;
};

std::vector<Scene> Scenes()
{
  hvr::Camera persp;
  const double pos[3] = { 2.1, 1.7, 2.6 };
  std::copy(pos, pos + 3, persp.Position);
  std::fill(persp.FocalPoint, persp.FocalPoint + 3, 0.5);
  persp.ViewAngle = 32;
  persp.Near = 0.1;
  persp.Far = 20;
  hvr::Camera ortho = persp;
  ortho.Parallel = true;
  ortho.ParallelScale = 0.85;
  const double opos[3] = { -1.2, 2.3, 1.9 };
  std::copy(opos, opos + 3, ortho.Position);
  hvr::Camera inside = persp;
  const double ipos[3] = { 0.42, 0.55, 0.47 }, ifoc[3] = { 0.9, 0.75, 0.1 };
  std::copy(ipos, ipos + 3, inside.Position);
  std::copy(ifoc, ifoc + 3, inside.FocalPoint);
  inside.ViewAngle = 75;
  inside.Near = 0.05;
  return { { "perspective", persp }, { "orthographic", ortho }, { "inside", inside } };
}

constexpr int kW = 36, kH = 30;

struct Comparison
{
  double Worst = 0;     // exact mode vs brute force, max over channels and pixels
  double WorstStep = 0; // brute force at 10^5 vs 5 10^4 steps
  double MaxAlpha = 0;  // the brightest pixel's opacity (the scene is not trivial)
  int Covered = 0;      // pixels whose ray meets the mesh
};

Comparison CompareWithBruteForce(const Scene& scene)
{
  const hvrtest::OwnedMesh mesh = TestMesh();
  const std::vector<Tet> tets = PrepareTets(mesh);
  const hvr::TransferFunction tf = RendererTF(kNodes, kUnit, true);
  hvr::View view;
  EXPECT_TRUE(view.Set(scene.Cam, kW, kH));
  hvr::FrameResult res;
  EXPECT_TRUE(hvr::RenderFrame(
    mesh.View(), view, tf, Options(hvr::Integration::Exact, 256), hvr::ThreadFor(2), res))
    << res.Error;
  Comparison cmp;
  for (int py = 0; py < kH; ++py)
  {
    for (int px = 0; px < kW; ++px)
    {
      const Ray r = PixelRay(scene.Cam, kW, kH, px, py);
      const std::vector<Hit> hits = RayHits(tets, r, scene.Cam.Near, scene.Cam.Far);
      double fine[4], coarse[4];
      BruteForcePixel(hits, r, kNodes, kUnit, 100000, fine);
      cmp.Covered += !hits.empty();
      cmp.MaxAlpha = std::max(cmp.MaxAlpha, fine[3]);
      // The step halved, on every third pixel (its cost).
      if ((px + py) % 3 == 0)
      {
        BruteForcePixel(hits, r, kNodes, kUnit, 50000, coarse);
      }
      for (int c = 0; c < 4; ++c)
      {
        const double got = res.RGBA[4 * (py * kW + px) + c];
        cmp.Worst = std::max(cmp.Worst, std::fabs(got - fine[c]));
        if ((px + py) % 3 == 0)
        {
          cmp.WorstStep = std::max(cmp.WorstStep, std::fabs(coarse[c] - fine[c]));
        }
      }
    }
  }
  std::printf("%s: exact mode vs brute force max %.2e (%.4f/255); brute force 5e4 vs 1e5 steps "
              "%.2e; %d of %d pixels covered, max opacity %.3f\n",
    scene.Name,
    cmp.Worst,
    cmp.Worst * 255,
    cmp.WorstStep,
    cmp.Covered,
    kW * kH,
    cmp.MaxAlpha);
  return cmp;
}

// Tolerance 2e-6 (1/2000 of 1/255). Measured max differences over the channels of
// premultiplied RGBA (g++ 12, x86-64): perspective 2.7e-7, orthographic 2.3e-7, inside the
// mesh 1.3e-7; the brute force's own error, from halving its step (5e4 against 1e5 steps,
// second order: its error at 1e5 steps is a third of the difference), 4.7e-9, 6.6e-9 and
// 3.6e-9. What is left is the exact mode's float storage: segment depths (2.4e-7 at a depth
// ~3), the scalar and its slope (6e-8 relative, times the steepest ramp, 80 per unit scalar
// at unit distance 0.7), the float partial carried between segments (6e-8 per segment, ~20
// cells per ray), the float image.
void CheckScene(int which)
{
  const Scene scene = Scenes()[which];
  const Comparison cmp = CompareWithBruteForce(scene);
  EXPECT_GT(cmp.Covered, kW * kH / 3) << scene.Name;
  EXPECT_GT(cmp.MaxAlpha, 0.3) << scene.Name;
  EXPECT_LT(cmp.WorstStep, 3e-8) << scene.Name;
  EXPECT_LT(cmp.Worst, 2e-6) << scene.Name;
}
} // namespace

TEST(Exact, MatchesBruteForcePerspective)
{
  CheckScene(0);
}

TEST(Exact, MatchesBruteForceOrthographic)
{
  CheckScene(1);
}

TEST(Exact, MatchesBruteForceWithTheCameraInsideTheMesh)
{
  CheckScene(2);
}

namespace
{
// ---- Analytic answers.

// Length of the ray p(z) = O + z D inside the axis-aligned box, from view depth zstart on
// (slabs), in world units.
double BoxLength(const Ray& r, const double lo[3], const double hi[3], double zstart)
{
  double t0 = zstart, t1 = 1e300;
  for (int i = 0; i < 3; ++i)
  {
    if (r.D[i] == 0)
    {
      if (r.O[i] <= lo[i] || r.O[i] >= hi[i])
      {
        return 0;
      }
      continue;
    }
    double ta = (lo[i] - r.O[i]) / r.D[i], tb = (hi[i] - r.O[i]) / r.D[i];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0 ? (t1 - t0) * std::sqrt(Dot(r.D, r.D)) : 0;
}

hvr::TransferFunction ConstantTF(double opacity, double unit, const double rgb[3])
{
  hvr::TransferFunction tf;
  const std::vector<float> c = { float(rgb[0]), float(rgb[1]), float(rgb[2]) };
  std::vector<float> table = c;
  table.insert(table.end(), c.begin(), c.end());
  EXPECT_TRUE(tf.Set(0, 1, table, { float(opacity), float(opacity) }, unit));
  return tf;
}
} // namespace

TEST(Exact, ConstantBlockIsBeerLambert)
{
  // tau constant: alpha = 1 - exp(-tau L) and colour c alpha over every ray, for tau L_max
  // from 1e-9 to 1e4 (L_max the longest ray; opacity a = min(1, tau L_max) per unit distance
  // u = a L_max / (tau L_max)). Tolerance 2e-6 alpha + 1e-6 tau: the float opacity carried from one
  // segment to the next (a rounding of 6e-8 each, ~15 cells per ray) and the float image,
  // and the float depths of the ray's ends (2.4e-7 at a depth ~3: an error of the length L
  // that is relative 3e-5 for the shortest chords at the block's edges, so absolute in tau
  // L). Before IntegrateRay carried the opacity as 1 - A, tau L = 1e-9 came out low (16% at
  // the first pixel that failed: the float transmittance kept only the last segments').
  const double lo[3] = { -0.6, -0.5, 2.2 }, hi[3] = { 0.55, 0.6, 3.1 };
  const hvrtest::OwnedMesh mesh = hvrtest::HexBlock(
    4, lo, hi, [](double, double, double) { return 0.5; }, true, 5);
  hvr::Camera persp;
  persp.Position[2] = 0;
  persp.FocalPoint[2] = 1;
  persp.ViewUp[0] = 0.2; // the view rolled against the block's faces
  persp.ViewAngle = 34;
  persp.Near = 0.1;
  hvr::Camera ortho = persp;
  ortho.Parallel = true;
  ortho.ParallelScale = 0.7;
  const double rgb[3] = { 1.0, 0.5, 0.25 };
  double worst = 0;
  for (const hvr::Camera& cam : { persp, ortho })
  {
    hvr::View view;
    ASSERT_TRUE(view.Set(cam, 40, 36));
    double lmax = 0;
    for (int py = 0; py < 36; ++py)
    {
      for (int px = 0; px < 40; ++px)
      {
        lmax = std::max(lmax, BoxLength(PixelRay(cam, 40, 36, px, py), lo, hi, cam.Near));
      }
    }
    for (double tauL : { 1e-9, 1e-6, 1e-3, 0.1, 1.0, 5.0, 30.0, 1e3, 1e4 })
    {
      // tau = a / u with a in (0, 1]
      const double a = std::min(1.0, tauL), u = a * lmax / tauL, tau = a / u;
      const hvr::TransferFunction tf = ConstantTF(a, u, rgb);
      hvr::FrameResult res;
      ASSERT_TRUE(hvr::RenderFrame(
        mesh.View(), view, tf, Options(hvr::Integration::Exact, 64), hvr::ThreadFor(2), res))
        << res.Error;
      int inside = 0;
      for (int py = 0; py < 36; ++py)
      {
        for (int px = 0; px < 40; ++px)
        {
          const double L = BoxLength(PixelRay(cam, 40, 36, px, py), lo, hi, cam.Near);
          const double alpha = -std::expm1(-tau * L);
          const float* p = &res.RGBA[4 * (py * 40 + px)];
          inside += L > 0;
          const double tol = 2e-6 * alpha + 1e-6 * tau;
          const double err = std::fabs(p[3] - alpha);
          worst = std::max(worst, err / tol);
          ASSERT_LE(err, tol) << "tau L_max " << tauL << " pixel " << px << "," << py << " alpha "
                              << p[3] << " expected " << alpha;
          for (int c = 0; c < 3; ++c)
          {
            ASSERT_LE(std::fabs(p[c] - rgb[c] * alpha), tol) << tauL << " channel " << c;
          }
        }
      }
      EXPECT_GT(inside, 600);
    }
  }
  std::printf("constant block: max opacity error %.2f of the tolerance\n", worst);
}

namespace
{
// One tet whose scalar is its world z (the vertices' z are floats, so the interpolated
// scalar is z exactly), between z = 1 and 1.75.
hvrtest::OwnedMesh RampTet()
{
  hvrtest::OwnedMesh m;
  m.Points = { -0.4, -0.3, 1.0, 0.5, -0.35, 1.25, 0.05, 0.45, 1.125, 0.0, 0.05, 1.75 };
  m.Tets = { 0, 1, 2, 3 };
  m.Scalars = { 1.0f, 1.25f, 1.125f, 1.75f };
  return m;
}

// The closed form of the ramp: along a ray p(z) = O + z D with world z = z (the camera looks
// down +z from z = 0; world length l dz, l = |D|), tau = k s = k z and c = c0 + (c1 - c0) z / 2
// (the nodes (0, c0, 0) and (2, c1, 2 k u)). The optical depth from the entry is
//   q(z) = k l (z^2 - z0^2) / 2,  T = exp(-q(z1)),
// and integrating c tau l exp(-q) dz by parts (tau l exp(-q) = -d/dz exp(-q)),
//   C = c(z0) - c(z1) T + (c1 - c0) / 2 J,   J = int_z0^z1 exp(-q(z)) dz,
// and with kappa = k l / 2, completing nothing (q is already a difference of squares):
//   J = exp(kappa z0^2) sqrt(pi / (4 kappa)) (erf(sqrt(kappa) z1) - erf(sqrt(kappa) z0)).
void RampClosedForm(double k,
  double l,
  double z0,
  double z1,
  const double c0[3],
  const double c1[3],
  double rgba[4])
{
  using LD = long double;
  const LD kappa = static_cast<LD>(k) * l / 2;
  const LD T = std::exp(-kappa * (static_cast<LD>(z1) * z1 - static_cast<LD>(z0) * z0));
  const LD sk = std::sqrt(kappa);
  const LD J = std::exp(kappa * z0 * z0) * std::sqrt(3.14159265358979323846264338L / (4 * kappa)) *
    (std::erf(sk * z1) - std::erf(sk * z0));
  for (int c = 0; c < 3; ++c)
  {
    const LD d = (static_cast<LD>(c1[c]) - c0[c]) / 2;
    rgba[c] = static_cast<double>((c0[c] + d * z0) - (c0[c] + d * z1) * T + d * J);
  }
  rgba[3] = static_cast<double>(1 - T);
}
} // namespace

TEST(Exact, LinearRampThroughOneTetMatchesItsClosedForm)
{
  // tau and the colour linear along every ray: one closed-form piece per pixel, against the
  // formula above (derived independently of HvrExactIntegral.h, evaluated in long double).
  // Tolerance 2e-6: float entry/exit depths and scalar (6e-8 relative of z ~ 1.5 and of the
  // slope) and the float image; the opacities reach ~0.9 (k = 2).
  const hvrtest::OwnedMesh mesh = RampTet();
  const std::vector<Tet> tets = PrepareTets(mesh);
  const double k = 2.0;
  const double c0[3] = { 0.1, 0.9, 0.3 }, c1[3] = { 0.9, 0.2, 0.6 };
  // Opacity s / 2 (0 at s = 0, 1 at s = 2) per unit distance 1 / (2 k): tau = k s.
  const std::vector<Node> nodes = { { 0, c0[0], c0[1], c0[2], 0 }, { 2, c1[0], c1[1], c1[2], 1 } };
  const hvr::TransferFunction ramp = RendererTF(nodes, 1 / (2 * k), true);
  hvr::Camera persp;
  persp.Position[2] = 0;
  persp.FocalPoint[2] = 1;
  persp.ViewAngle = 40;
  persp.Near = 0.1;
  hvr::Camera ortho = persp;
  ortho.Parallel = true;
  ortho.ParallelScale = 0.55;
  double worst = 0, brightest = 0;
  for (const hvr::Camera& cam : { persp, ortho })
  {
    hvr::View view;
    ASSERT_TRUE(view.Set(cam, 48, 40));
    hvr::FrameResult res;
    ASSERT_TRUE(hvr::RenderFrame(
      mesh.View(), view, ramp, Options(hvr::Integration::Exact, 32), hvr::SequentialFor(), res))
      << res.Error;
    int covered = 0;
    for (int py = 0; py < 40; ++py)
    {
      for (int px = 0; px < 48; ++px)
      {
        const Ray r = PixelRay(cam, 48, 40, px, py);
        double z0 = cam.Near, z1 = cam.Far, want[4] = { 0, 0, 0, 0 };
        if (ClipRayToTet(r, tets[0], z0, z1))
        {
          RampClosedForm(k, std::sqrt(Dot(r.D, r.D)), z0, z1, c0, c1, want);
          ++covered;
        }
        brightest = std::max(brightest, want[3]);
        for (int c = 0; c < 4; ++c)
        {
          const double d = std::fabs(res.RGBA[4 * (py * 48 + px) + c] - want[c]);
          worst = std::max(worst, d);
          ASSERT_LE(d, 2e-6) << px << "," << py << " channel " << c;
        }
      }
    }
    EXPECT_GT(covered, 200);
  }
  EXPECT_GT(brightest, 0.8);
  std::printf("ramp through one tet: max difference to the closed form %.2e (max opacity %.3f)\n",
    worst,
    brightest);
}

namespace
{
// ---- The ray kernel (IntegrateRay) at its extremes: segments built by hand.

// A transfer function whose model is the given nodes (opacity per unit distance 1).
hvr::TransferFunction ModelOnly(const std::vector<Node>& nodes)
{
  return RendererTF(nodes, 1.0, true);
}

// The ray [z0, z1] of view depth (world length = depth) cut into n contiguous segments with
// the scalar going linearly from s0 to s1, integrated and closed: the ray's partials.
std::vector<hvr::Partial> IntegrateCut(const hvr::TransferFunction& tf,
  double z0,
  double z1,
  double s0,
  double s1,
  int n,
  float stop,
  hvr::RayState& ray,
  int64_t& pieces)
{
  std::vector<hvr::ExactSegment> segs(n);
  for (int i = 0; i < n; ++i)
  {
    hvr::ExactSegment& e = segs[i];
    e.Pixel = 0;
    e.First = i;
    e.ZIn = i == 0 ? static_cast<float>(z0) : segs[i - 1].ZOut;
    e.ZOut = static_cast<float>(z0 + (z1 - z0) * (i + 1) / n);
    const double f = (e.ZIn - z0) / (z1 - z0);
    e.Value = static_cast<float>(s0 + (s1 - s0) * f);
    e.Slope = static_cast<float>((s1 - s0) / (z1 - z0));
  }
  ray = hvr::RayState();
  ray.Exact = true;
  ray.Length = 1.f;
  ray.DepthBegin = z0;
  ray.DepthScale = 1.0 / (z1 - z0);
  std::vector<hvr::Partial> closed;
  pieces = hvr::IntegrateRay(tf, segs.data(), n, stop, ray, closed);
  hvr::CloseRay(ray, closed);
  return closed;
}
} // namespace

TEST(ExactKernel, ConstantAttenuationFrom1e9To1e4InAnyNumberOfSegments)
{
  // alpha = 1 - exp(-tau L) and C = c alpha, with L the float depths' difference (the
  // segments' ends are floats), relative to 1e-6 + 6e-8 n (float partials: a few roundings
  // of 6e-8, and one per segment of the colour and opacity carried as floats; plus 2.2e-16
  // per piece, the double transmittance's rounding near 1),
  // for one ray cut into 1 to 300 segments: the opacity of the segments in front must not be
  // lost to the float transmittance carried between segments (it was, below 6e-8 per
  // segment: see the fix of IntegrateRay). Also very short segments (a few float ulps of the
  // depth) and very long ones (depth 1e4 .. 3e4).
  const double c[3] = { 0.9, 0.4, 0.2 };
  struct Range
  {
    double Z0, Z1;
  };
  for (const Range& r : { Range{ 2.0, 3.5 }, Range{ 1.0, 1.0 + 3e-5 }, Range{ 1e4, 3e4 } })
  {
    for (int n : { 1, 3, 40, 300 })
    {
      // The length as the kernel sees it: the float depths of the ends.
      const double L = static_cast<double>(static_cast<float>(r.Z1)) - static_cast<float>(r.Z0);
      for (double tauL : { 1e-9, 1e-6, 1e-3, 0.1, 1.0, 10.0, 100.0, 1e4 })
      {
        const double tau = tauL / L;
        if (tau > 1e6)
        {
          continue; // above the largest attenuation a transfer function gives (a = 1, u = 1e-6)
        }
        hvr::TransferFunction tf;
        const std::vector<float> rgb = { float(c[0]), float(c[1]), float(c[2]) };
        std::vector<float> table = rgb;
        table.insert(table.end(), rgb.begin(), rgb.end());
        ASSERT_TRUE(tf.Set(0, 1, table, { 1.f, 1.f }, 1 / tau));
        hvr::RayState ray;
        int64_t pieces = 0;
        const auto closed = IntegrateCut(tf, r.Z0, r.Z1, 0.5, 0.5, n, 2.f, ray, pieces);
        SCOPED_TRACE(testing::Message()
          << "depths " << r.Z0 << ".." << r.Z1 << ", " << n << " segments, tau L " << tauL);
        ASSERT_EQ(closed.size(), 1u);
        int nonEmpty = 0; // the short range's segments are a few float ulps, some none
        for (int i = 0; i < n; ++i)
        {
          nonEmpty += static_cast<float>(r.Z0 + (r.Z1 - r.Z0) * (i + 1) / n) >
            static_cast<float>(r.Z0 + (r.Z1 - r.Z0) * i / n);
        }
        EXPECT_EQ(pieces, nonEmpty);
        const double alpha = -std::expm1(-static_cast<double>(static_cast<float>(tau)) * L);
        const hvr::Partial& p = closed[0];
        // The colour and A are floats from one segment to the next: a rounding each.
        // (and T, a double near 1, rounds to 1.1e-16 at each of the n pieces).
        const double tol = (1e-6 + 6e-8 * n) * alpha + 2.2e-16 * n;
        EXPECT_LE(std::fabs(p.A - alpha), tol) << p.A << " vs " << alpha;
        EXPECT_LE(std::fabs(p.R - c[0] * alpha), tol);
        EXPECT_LE(std::fabs(p.G - c[1] * alpha), tol);
        EXPECT_LE(std::fabs(p.B - c[2] * alpha), tol);
        EXPECT_EQ(p.ZStart, 0.f);
        EXPECT_EQ(p.ZEnd, 1.f);
      }
    }
  }
}

TEST(ExactKernel, NearlyConstantAttenuationTendsToTheConstantOne)
{
  // tau from tau0 to tau0 (1 + eps) and the colour linear along one segment: the closed
  // forms' removable singularity at eps = 0, passed through the ray kernel. Against the
  // constant-tau answer (tau0 (1 + eps / 2), by parts: C = c0 - c1 T + (c1 - c0) (1 - T) / m)
  // to eps times the answer's size plus float rounding.
  const double c0[3] = { 0.1, 0.5, 0.9 }, c1[3] = { 0.8, 0.2, 0.3 };
  for (double m : { 1e-4, 0.03, 0.6, 3.0, 40.0 })
  {
    for (double eps : { 0.0, 1e-12, 1e-9, 1e-6, 1e-4 })
    {
      const double tau0 = m / (1 + eps / 2); // float rounding of the nodes is in tfTau below
      const std::vector<Node> nodes = { { 0, c0[0], c0[1], c0[2], tau0 / 64 },
        { 1, c1[0], c1[1], c1[2], tau0 * (1 + eps) / 64 } };
      const hvr::TransferFunction tf = RendererTF(nodes, 1 / 64.0, true);
      hvr::RayState ray;
      int64_t pieces = 0;
      const auto closed = IntegrateCut(tf, 1.0, 2.0, 0.0, 1.0, 1, 2.f, ray, pieces);
      ASSERT_EQ(closed.size(), 1u);
      double v0[4], v1[4];
      tf.ModelValue(0, 0.0, v0);
      tf.ModelValue(0, 1.0, v1);
      const long double mm = (static_cast<long double>(v0[3]) + v1[3]) / 2;
      const long double T = std::exp(-mm);
      const double tol = 2 * eps + 1e-6;
      EXPECT_LE(std::fabs(closed[0].A - (1 - T)), tol * (1 - T)) << m << " " << eps;
      const float got[3] = { closed[0].R, closed[0].G, closed[0].B };
      for (int k = 0; k < 3; ++k)
      {
        const long double want = c0[k] - c1[k] * T + (c1[k] - c0[k]) * (1 - T) / mm;
        EXPECT_LE(std::fabs(got[k] - want), tol * (1 - T)) << m << " " << eps << " ch " << k;
      }
    }
  }
}

TEST(ExactKernel, ConstantColourIsColourTimesOpacityAcrossBreakpoints)
{
  // The opacity of kNodes with one colour: every piece's colour is c alpha, so the ray's is.
  std::vector<Node> nodes = kNodes;
  for (Node& p : nodes)
  {
    p.R = 0.25;
    p.G = 0.5;
    p.B = 1.0;
  }
  const hvr::TransferFunction tf = ModelOnly(nodes);
  for (double s1 : { 1.0, 0.0 }) // the scalar rising and falling along the ray
  {
    hvr::RayState ray;
    int64_t pieces = 0;
    const auto closed = IntegrateCut(tf, 1.0, 1.8, 1.0 - s1, s1, 5, 2.f, ray, pieces);
    ASSERT_EQ(closed.size(), 1u);
    EXPECT_GE(pieces, 7); // the scalar crossed the 6 inner breakpoints with opacity
    const hvr::Partial& p = closed[0];
    EXPECT_GT(p.A, 0.2f);
    EXPECT_NEAR(p.R, 0.25f * p.A, 1e-6f * p.A);
    EXPECT_NEAR(p.G, 0.5f * p.A, 1e-6f * p.A);
    EXPECT_NEAR(p.B, 1.0f * p.A, 1e-6f * p.A);
  }
}

TEST(ExactKernel, OpacityDoesNotDependOnTheDirectionOfTheRay)
{
  // T = exp(-int tau) is the same both ways; the colour is not (the front is seen first).
  const hvr::TransferFunction tf = ModelOnly(kNodes);
  hvr::RayState ray;
  int64_t up = 0, down = 0;
  const auto a = IntegrateCut(tf, 1.0, 2.5, 0.05, 0.95, 7, 2.f, ray, up);
  const auto b = IntegrateCut(tf, 1.0, 2.5, 0.95, 0.05, 7, 2.f, ray, down);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(up, down);
  EXPECT_GT(a[0].A, 0.3f);
  EXPECT_NEAR(a[0].A, b[0].A, 1e-6f);
  EXPECT_GT(std::fabs(a[0].R - b[0].R), 1e-3f);
}

TEST(ExactKernel, ZeroOpacityStretchesAddNothingAndBreakNoPartial)
{
  // Scalar 0.1 .. 0.29 has zero opacity in kNodes: alone, no piece and no partial; between
  // visible stretches, the ray's one partial goes on through it.
  const hvr::TransferFunction tf = ModelOnly(kNodes);
  hvr::RayState ray;
  int64_t pieces = 0;
  auto closed = IntegrateCut(tf, 1.0, 3.0, 0.1, 0.29, 4, 2.f, ray, pieces);
  EXPECT_EQ(pieces, 0);
  EXPECT_TRUE(closed.empty());
  EXPECT_EQ(ray.Front, 0.f);
  // visible (0.6 .. 0.4), invisible (0.2 .. 0.1), visible (0.4 .. 0.6): one partial, and its
  // opacity is that of the two visible stretches composited.
  std::vector<hvr::ExactSegment> segs = { { 0, 0, 1.0f, 1.5f, 0.6f, -0.4f },
    { 0, 1, 1.5f, 2.0f, 0.2f, -0.2f },
    { 0, 2, 2.0f, 2.5f, 0.4f, 0.4f } };
  ray = hvr::RayState();
  ray.Exact = true;
  ray.Length = 1.f;
  ray.DepthBegin = 1.0;
  ray.DepthScale = 1 / 1.5;
  closed.clear();
  pieces = hvr::IntegrateRay(tf, segs.data(), 3, 2.f, ray, closed);
  hvr::CloseRay(ray, closed);
  ASSERT_EQ(closed.size(), 1u);
  hvr::RayState one;
  int64_t p1 = 0;
  const auto first = IntegrateCut(tf, 1.0, 1.5, 0.6, 0.4, 1, 2.f, one, p1);
  ASSERT_EQ(first.size(), 1u);
  const double t1 = 1 - first[0].A; // the third stretch is the first reversed: same opacity
  EXPECT_NEAR(closed[0].A, 1 - t1 * t1, 1e-6);
  EXPECT_EQ(closed[0].ZStart, 0.f);
  EXPECT_EQ(closed[0].ZEnd, 1.f);
}

TEST(ExactKernel, OpaquePiecesShowTheirFrontAndStopTheRay)
{
  // tau L = 1e4 right at the entry: alpha is 1 and the colour the entry's (the light from
  // behind the first 1e-3 of the piece is e^-10 of it); with early termination the ray is done
  // after that piece, takes nothing from the next segment, and its partial ends where the
  // piece ended.
  const std::vector<Node> nodes = { { 0, 0.2, 0.4, 0.6, 1 }, { 1, 1.0, 0.0, 0.0, 1 } };
  const hvr::TransferFunction tf = RendererTF(nodes, 1e-4, true);
  for (float stop : { 2.f, 0.999f })
  {
    hvr::RayState ray;
    int64_t pieces = 0;
    const auto closed = IntegrateCut(tf, 1.0, 3.0, 0.0, 1.0, 2, stop, ray, pieces);
    ASSERT_EQ(closed.size(), 1u);
    EXPECT_EQ(closed[0].A, 1.f);
    EXPECT_NEAR(closed[0].R, 0.2f, 2e-4f);
    EXPECT_NEAR(closed[0].G, 0.4f, 2e-4f);
    EXPECT_NEAR(closed[0].B, 0.6f, 2e-4f);
    EXPECT_EQ(ray.Done, stop < 1.f);
    EXPECT_EQ(pieces, stop < 1.f ? 1 : 2);
    EXPECT_EQ(closed[0].ZEnd, stop < 1.f ? 0.5f : 1.f);
  }
  // Nearly opaque, not quite: 1 - alpha = e^-14 = 8.3e-7 survives in the float opacity.
  const hvr::TransferFunction near1 = RendererTF(nodes, 1 / 7.0, true);
  hvr::RayState ray;
  int64_t pieces = 0;
  const auto closed = IntegrateCut(near1, 1.0, 3.0, 0.0, 1.0, 3, 2.f, ray, pieces);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_NEAR(1 - closed[0].A, std::exp(-14.0), 1.2e-7);
}

TEST(Exact, SampledModeConvergesToIt)
{
  // The same transfer function for both modes (the table only: the exact mode integrates its
  // entries as breakpoints, the function the sampled mode samples). Error of the sampled
  // image against the exact one, over the channels of the covered pixels, as the samples per
  // ray S double from 32 to 4096 (perspective scene of the brute-force test).
  // Measured (g++ 12, x86-64):
  //   S      32      64      128     256     512     1024    2048    4096
  //   max    4.5e-2  2.0e-2  1.2e-2  5.1e-3  2.2e-3  1.3e-3  5.5e-4  3.5e-4
  //   rms    9.6e-3  4.0e-3  2.0e-3  1.1e-3  4.8e-4  2.6e-4  1.2e-4  6.4e-5
  // fitted order of the rms error 1.02 (each doubling divides it by 1.8 to 2.4).
  // The order is 1: a sample stands for the slab [z_k - dz/2, z_k + dz/2] of the frame's
  // depth sampling, and where the ray enters and leaves the mesh (and crosses a steep ramp)
  // the slab grid does not follow, which costs O(dz) there; the midpoint rule's O(dz^2)
  // inside is below it. Asserted: the fitted order of the RMS error within [0.8, 1.3], each
  // doubling of S cutting the RMS error (at least by 1/4), the max error shrinking over every
  // two doublings.
  const hvrtest::OwnedMesh mesh = TestMesh();
  const hvr::TransferFunction tf = RendererTF(kNodes, kUnit, false);
  hvr::View view;
  ASSERT_TRUE(view.Set(Scenes()[0].Cam, kW, kH));
  hvr::FrameResult exact;
  ASSERT_TRUE(hvr::RenderFrame(
    mesh.View(), view, tf, Options(hvr::Integration::Exact, 64), hvr::ThreadFor(2), exact));
  std::vector<double> rms, worst;
  std::vector<int> counts;
  for (int S = 32; S <= 4096; S *= 2)
  {
    hvr::FrameResult sampled;
    ASSERT_TRUE(hvr::RenderFrame(
      mesh.View(), view, tf, Options(hvr::Integration::Sampled, S), hvr::ThreadFor(2), sampled));
    double sum = 0, mx = 0;
    int n = 0;
    for (size_t i = 0; i < exact.RGBA.size(); i += 4)
    {
      if (exact.RGBA[i + 3] == 0.f)
      {
        continue;
      }
      for (int c = 0; c < 4; ++c)
      {
        const double d = sampled.RGBA[i + c] - exact.RGBA[i + c];
        sum += d * d;
        mx = std::max(mx, std::fabs(d));
        ++n;
      }
    }
    counts.push_back(S);
    rms.push_back(std::sqrt(sum / n));
    worst.push_back(mx);
    std::printf("S = %4d: max %.3e, rms %.3e\n", S, mx, rms.back());
  }
  // Least-squares slope of log2(rms) against log2(S).
  const int m = static_cast<int>(rms.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < m; ++i)
  {
    const double x = std::log2(counts[i]), y = std::log2(rms[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double order = -(m * sxy - sx * sy) / (m * sxx - sx * sx);
  std::printf("convergence order of the rms error: %.3f\n", order);
  EXPECT_GE(order, 0.8);
  EXPECT_LE(order, 1.3);
  for (int i = 1; i < m; ++i)
  {
    EXPECT_LT(rms[i], 0.75 * rms[i - 1]) << "S = " << counts[i];
    if (i >= 2)
    {
      EXPECT_LT(worst[i], worst[i - 2]) << "S = " << counts[i];
    }
  }
}

// Regression: the exact picture does not depend on the samples per ray (they only cut the
// depth into slabs). A cell between two sample depths used to be left out of the binning.
TEST(Exact, ThePictureDoesNotDependOnTheSamplesPerRay)
{
  const hvrtest::OwnedMesh mesh = TestMesh();
  const hvr::TransferFunction tf = RendererTF(kNodes, kUnit, true);
  hvr::View view;
  ASSERT_TRUE(view.Set(Scenes()[0].Cam, kW, kH));
  hvr::FrameResult ref;
  ASSERT_TRUE(hvr::RenderFrame(
    mesh.View(), view, tf, Options(hvr::Integration::Exact, 512), hvr::ThreadFor(2), ref));
  for (int s : { 1, 2, 7, 64 })
  {
    hvr::FrameResult r;
    ASSERT_TRUE(hvr::RenderFrame(
      mesh.View(), view, tf, Options(hvr::Integration::Exact, s), hvr::ThreadFor(2), r));
    ASSERT_EQ(r.RGBA.size(), ref.RGBA.size());
    float worst = 0;
    for (size_t i = 0; i < r.RGBA.size(); ++i)
    {
      worst = std::max(worst, std::fabs(r.RGBA[i] - ref.RGBA[i]));
    }
    EXPECT_LE(worst, 2e-6f) << s << " samples per ray";
    EXPECT_EQ(r.Stats.Totals().Sampling.CellsSampled, ref.Stats.Totals().Sampling.CellsSampled)
      << s;
  }
}
