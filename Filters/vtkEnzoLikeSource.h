/**
 * @class   vtkEnzoLikeSource
 * @brief   Generates an "Enzo-like" cosmology test mesh: graded tetrahedra with a log-density.
 *
 * The output is a vtkUnstructuredGrid of VTK_TETRA cells only, generated in memory (no files).
 *
 * Mesh: a rectilinear grid of n x n x n hexahedra over Bounds (default [0,1]^3), with
 * n = round(cbrt(NumberOfCells / 6)) (at least 1), each hexahedron split into 6 tetrahedra by
 * the Kuhn (Freudenthal) split along its main diagonal (i,j,k)-(i+1,j+1,k+1). The split is the
 * same in every hexahedron, so the mesh is conforming, also across piece boundaries, and every
 * tetrahedron has positive volume (VTK orientation). The total is 6 n^3 tetrahedra
 * (GetActualNumberOfCells); the output reports the count of its piece.
 *
 * Grading: the cell widths vary along each axis like an adaptively refined cosmology grid.
 * Along axis d the width is proportional to 1 / (1 + (WidthRatio - 1) m_d(x)), where m_d is the
 * marginal of the density along d (the density integrated over the other two axes, analytically
 * for the clumps and filaments), normalised to [0, 1]. The ratio of the largest to the smallest
 * width along each axis is therefore at most about WidthRatio (default 20): typically 13-20 at
 * the default 55^3 hexahedra, 10-18 at 32^3, less on coarser grids. Points are the tensor
 * product of these per-axis 1D coordinate arrays, so a point shared by two pieces has
 * bit-identical coordinates in both.
 *
 * Point data: one vtkFloatArray named "density" (1 component, the active scalars) holding
 * log10 of a cosmology-like density rho (not rho itself). With u the point position normalised
 * to [0,1]^3 within Bounds:
 * - background: 1 + 0.8 s(u), where s in [-1, 1] is a sum of 6 random long-wavelength cosine
 *   modes (rho in [0.2, 1.8]: voids and walls);
 * - NumberOfHalos (default 20) cored clumps A / (1 + (r/a)^2)^2 (r^-4 tails) with random
 *   centres in [0.08, 0.92]^3, core radii a in [0.008, 0.04] and masses spanning 2 decades,
 *   so the peaks reach 10^1 to about 10^5;
 * - NumberOfFilaments (default 8) Gaussian tubes (width 0.006-0.015, peak 10-50) along the
 *   segments joining a random halo to its nearest not yet connected neighbour.
 * log10(rho) thus typically ranges from about -0.5 to 4-5 (Seed 0, default size: -0.36 to 4.79).
 * All random choices come from a std::mt19937 seeded with Seed (default 0), drawn in a
 * platform-independent way. The value is a pure function of the point coordinates (and the
 * parameters), so points shared by two pieces get bit-identical values.
 *
 * Pieces: the source handles piece requests (CAN_HANDLE_PIECE_REQUEST). For piece p of N
 * (UPDATE_PIECE_NUMBER, UPDATE_NUMBER_OF_PIECES; default 0 of 1) the hexahedron index box
 * [0,n)^3 is split into N blocks by recursive bisection (the longest index extent is cut, N
 * pieces into floor(N/2) and ceil(N/2) with the cut at the matching fraction), and only the
 * tetrahedra of block p and the points they use are generated (points on block faces appear in
 * both neighbouring pieces). Blocks may be empty (for example when N > n^3); an empty block, or
 * a piece number out of range, gives an empty but valid grid (with an empty "density" array).
 * GetPieceExtent returns a piece's block. No ghost cells are generated.
 *
 * Cost: about 45 bytes per tetrahedron; 1M tetrahedra take about 0.03-0.2 s on one core (the
 * point and cell loops use vtkSMPTools).
 */

#ifndef vtkEnzoLikeSource_h
#define vtkEnzoLikeSource_h

#include "HybridVolumeFiltersModule.h" // For export macro
#include "vtkUnstructuredGridAlgorithm.h"

class HYBRIDVOLUMEFILTERS_EXPORT vtkEnzoLikeSource : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkEnzoLikeSource* New();
  vtkTypeMacro(vtkEnzoLikeSource, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Approximate total number of tetrahedra over all pieces; the grid has
   * n = round(cbrt(NumberOfCells / 6)) hexahedra along each axis, 6 n^3 tetrahedra in all
   * (see GetActualNumberOfCells). Default 1000000, range [6, 2000000000].
   */
  vtkSetClampMacro(NumberOfCells, vtkIdType, 6, 2000000000);
  vtkGetMacro(NumberOfCells, vtkIdType);
  ///@}

  ///@{
  /**
   * Spatial extent of the mesh (xmin, xmax, ymin, ymax, zmin, zmax). Default [0,1]^3. Each max
   * must be greater than its min (and all finite), otherwise RequestData fails with an error.
   * The density field is defined relative to the bounds (it is stretched with them).
   */
  vtkSetVector6Macro(Bounds, double);
  vtkGetVector6Macro(Bounds, double);
  ///@}

  ///@{
  /**
   * Seed of the std::mt19937 generator that places the modes, halos and filaments. Default 0;
   * any value.
   */
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /**
   * Number of dense clumps (halos) in the density field. Default 20, range [0, 1000].
   */
  vtkSetClampMacro(NumberOfHalos, int, 0, 1000);
  vtkGetMacro(NumberOfHalos, int);
  ///@}

  ///@{
  /**
   * Number of filaments joining pairs of halos (none if there are fewer than 2 halos).
   * Default 8, range [0, 1000].
   */
  vtkSetClampMacro(NumberOfFilaments, int, 0, 1000);
  vtkGetMacro(NumberOfFilaments, int);
  ///@}

  ///@{
  /**
   * Target ratio of the largest to the smallest cell width along each axis (1 gives a uniform
   * grid). The realised ratio approaches it on fine grids. Default 20, range [1, 1000].
   */
  vtkSetClampMacro(WidthRatio, double, 1.0, 1000.0);
  vtkGetMacro(WidthRatio, double);
  ///@}

  /**
   * Number of hexahedra along each axis for the current NumberOfCells (all three equal,
   * round(cbrt(NumberOfCells / 6)), at least 1). Needs no update.
   */
  void GetGridResolution(int res[3]);

  /**
   * Total number of tetrahedra over all pieces for the current NumberOfCells: 6 n^3.
   */
  vtkIdType GetActualNumberOfCells();

  /**
   * Block of piece `piece` out of `numPieces` for the current grid resolution, as an inclusive
   * point index extent (i0, i1, j0, j1, k0, k1): the piece holds the hexahedra
   * i0 <= i < i1, j0 <= j < j1, k0 <= k < k1, i.e. (i1-i0)(j1-j0)(k1-k0) hexahedra (6 tetrahedra
   * each), possibly 0. A piece out of range (or numPieces < 1) gives all zeros.
   */
  void GetPieceExtent(int piece, int numPieces, int extent[6]);

  /**
   * Same as GetPieceExtent for a given resolution (hexahedra per axis).
   */
  static void ComputePieceExtent(const int res[3], int piece, int numPieces, int extent[6]);

protected:
  vtkEnzoLikeSource();
  ~vtkEnzoLikeSource() override;

  int RequestInformation(vtkInformation* request,
    vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request,
    vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  vtkIdType NumberOfCells = 1000000;
  double Bounds[6] = { 0.0, 1.0, 0.0, 1.0, 0.0, 1.0 };
  int Seed = 0;
  int NumberOfHalos = 20;
  int NumberOfFilaments = 8;
  double WidthRatio = 20.0;

private:
  vtkEnzoLikeSource(const vtkEnzoLikeSource&) = delete;
  void operator=(const vtkEnzoLikeSource&) = delete;
};

#endif
