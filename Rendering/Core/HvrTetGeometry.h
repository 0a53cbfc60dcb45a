// The geometry of one tetrahedron in view space, as the samplers and the cost model use it:
// vertices, inward face planes with a proven bound on their rounding error, and the linear
// scalar field (perspective correct: linear in view space, which is world space rotated).
//
// A point p is inside iff h_f(p) = N_f . p - D_f > 0 for the four faces f. A computed h_f
// that is farther than Delta_f from zero has the sign of the exact one; closer points are
// decided by the exact predicates of HvrPredicates.h (ExactInside), with the symbolic
// perturbation that gives a point on a shared face to exactly one of the cells.
#ifndef HvrTetGeometry_h
#define HvrTetGeometry_h

#include "HvrMesh.h"
#include "HvrPredicates.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace hvr
{
namespace geometry
{
inline double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline void Sub(const double a[3], const double b[3], double c[3])
{
  c[0] = a[0] - b[0];
  c[1] = a[1] - b[1];
  c[2] = a[2] - b[2];
}
inline void Cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
inline double Norm1(const double a[3])
{
  return std::fabs(a[0]) + std::fabs(a[1]) + std::fabs(a[2]);
}

// Faces (a, b, c) of a positively oriented tet (Orient3D(v0, v1, v2, v3) > 0), each listed
// so that the opposite vertex lies on its positive side.
constexpr int FaceVerts[4][3] = { { 0, 1, 2 }, { 0, 3, 1 }, { 0, 2, 3 }, { 1, 3, 2 } };

} // namespace geometry

/// Per-cell data the rasterizer needs, rebuilt each time a cell is sampled in a brick.
struct TetSetup
{
  double V[4][3];
  double N[4][3]; // inward normals: h_f(p) = N_f . p - D_f > 0 inside
  double D[4];
  double Delta[4]; // proven bound on |h_f(p) computed - exact| (times a safety factor)
  double G[3];     // scalar gradient in view space
  double SC;       // scalar at the view origin: s(p) = SC + G . p
  bool Constant;
  float Value;

  /// Sets up tetrahedron `cell` from the view-space points; `orientation` is the sign of
  /// Orient3D of its vertices in mesh order if the caller knows it (0: computed here).
  /// Returns false for a flat cell or one whose scalar gradient cannot be computed.
  bool Init(const TetMesh& mesh, const double* viewPts, int64_t cell, int orientation = 0)
  {
    using namespace geometry;
    int64_t id[4];
    for (int i = 0; i < 4; ++i)
    {
      id[i] = mesh.PointId(cell, i);
      for (int c = 0; c < 3; ++c)
      {
        this->V[i][c] = viewPts[3 * id[i] + c];
      }
    }
    const int orient =
      orientation != 0 ? orientation : Orient3D(this->V[0], this->V[1], this->V[2], this->V[3]);
    if (orient == 0)
    {
      return false;
    }
    if (orient < 0)
    {
      std::swap(id[0], id[1]);
      for (int c = 0; c < 3; ++c)
      {
        std::swap(this->V[0][c], this->V[1][c]);
      }
    }
    double r = 0;
    for (int i = 0; i < 4; ++i)
    {
      r = std::max(r,
        std::max(
          std::fabs(this->V[i][0]), std::max(std::fabs(this->V[i][1]), std::fabs(this->V[i][2]))));
    }
    for (int f = 0; f < 4; ++f)
    {
      const double* a = this->V[FaceVerts[f][0]];
      const double* b = this->V[FaceVerts[f][1]];
      const double* c = this->V[FaceVerts[f][2]];
      double u[3], v[3];
      Sub(b, a, u);
      Sub(c, a, v);
      Cross(u, v, this->N[f]);
      this->D[f] = Dot(this->N[f], a);
      const double m =
        Norm1(u) * Norm1(v) * 4.0 * r + Norm1(this->N[f]) * 2.0 * r + std::fabs(this->D[f]);
      this->Delta[f] = 1e-12 * m + 1e-300;
    }
    if (mesh.CellScalars)
    {
      this->Constant = true;
      this->Value = mesh.Scalars[cell];
      this->G[0] = this->G[1] = this->G[2] = 0;
      this->SC = this->Value;
      return true;
    }
    this->Constant = false;
    double e1[3], e2[3], e3[3];
    Sub(this->V[1], this->V[0], e1);
    Sub(this->V[2], this->V[0], e2);
    Sub(this->V[3], this->V[0], e3);
    double c23[3], c31[3], c12[3];
    Cross(e2, e3, c23);
    Cross(e3, e1, c31);
    Cross(e1, e2, c12);
    const double det = Dot(e1, c23);
    if (!(det != 0) || !std::isfinite(det))
    {
      return false;
    }
    const double s0 = mesh.Scalars[id[0]];
    const double d1 = mesh.Scalars[id[1]] - s0;
    const double d2 = mesh.Scalars[id[2]] - s0;
    const double d3 = mesh.Scalars[id[3]] - s0;
    for (int c = 0; c < 3; ++c)
    {
      this->G[c] = (d1 * c23[c] + d2 * c31[c] + d3 * c12[c]) / det;
    }
    this->SC = s0 - Dot(this->G, this->V[0]);
    return true;
  }

  bool ExactInside(const double p[3]) const
  {
    using geometry::FaceVerts;
    for (int f = 0; f < 4; ++f)
    {
      if (Orient3DPerturbed(
            this->V[FaceVerts[f][0]], this->V[FaceVerts[f][1]], this->V[FaceVerts[f][2]], p) <= 0)
      {
        return false;
      }
    }
    return true;
  }
};

} // namespace hvr

#endif
