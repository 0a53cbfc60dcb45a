// Exact geometric predicates with symbolic perturbation of the query point.
//
// The sampler decides "is sample point p inside tetrahedron T" with these, so that a sample
// lying exactly on a face, edge or vertex shared by several cells is claimed by exactly one
// of them, whatever the order of the vertices and whichever process evaluates it. The
// decision depends only on the coordinates (not on point ids), so it stays consistent when
// neighbouring cells live on different ranks.
#ifndef HvrPredicates_h
#define HvrPredicates_h

namespace hvr
{

/// Exact sign of ((b-a) x (c-a)) . (d-a): +1 if d lies on the side the normal of the
/// counter-clockwise triangle (a,b,c) points to, -1 on the other side, 0 if coplanar.
/// Floating-point filter first; exact expansion arithmetic only when the filter is unsure.
int Orient3D(const double a[3], const double b[3], const double c[3], const double d[3]);

/// Exact sign of the 2D orientation (b-a) x (c-a) using the coordinates (i, j) of the
/// points, with (i, j) in {(1,2), (2,0), (0,1)}: the x, y or z component of the normal.
int NormalComponentSign(const double a[3], const double b[3], const double c[3], int axis);

/// Orient3D of the query point d perturbed symbolically by eps*(1, eps, eps^2)
/// (eps -> 0+). Never 0 unless a, b, c are collinear. Consistent: for a face shared by two
/// cells with opposite orientation the two results are exactly opposite.
int Orient3DPerturbed(const double a[3], const double b[3], const double c[3], const double d[3]);

/// Number of exact (slow-path) evaluations so far in this thread; for tests and stats.
long long ExactPredicateCount();

} // namespace hvr

#endif
