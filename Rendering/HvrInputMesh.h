// The mapper's tetrahedral view of its input (VTK glue): world-space points, tetrahedra (the
// input's hexahedra, voxels, wedges and pyramids split conformingly, HvrTetrahedralize.h) and
// one float scalar per point or cell (of a vector array: its magnitude or one component),
// rebuilt only when the input, the scalar array, the component selection or the volume's
// matrix change. When every cell is a tetrahedron, VTK's own arrays are read in place
// (connectivity of 32- or 64-bit ids, float or double points, a one-component float scalar
// array): nothing VTK already holds is copied. Only what differs is copied: points moved by
// the volume's matrix, scalars of another type or selected from a vector array.
#ifndef HvrInputMesh_h
#define HvrInputMesh_h

#include "HvrMesh.h"
#include "vtkDataArray.h"    // for vtkSmartPointer<vtkDataArray>
#include "vtkSmartPointer.h" // for vtkSmartPointer
#include "vtkType.h"         // for vtkMTimeType

#include <vector>

class vtkDataArray;
class vtkAbstractVolumeMapper;
class vtkDataSet;
class vtkMatrix4x4;
class vtkObject;
class vtkUnstructuredGridBase;

/// Which value of each tuple of the scalar array is rendered.
struct HvrScalarSelection
{
  /// false: the array must have one component; true: Magnitude or Component select the
  /// value of a multi-component array (a one-component array is rendered as it is).
  bool Vectors = false;
  bool Magnitude = false; ///< the Euclidean norm of the components (computed in double)
  int Component = 0;      ///< else this component (0-based)

  bool operator==(const HvrScalarSelection& o) const
  {
    return this->Vectors == o.Vectors && this->Magnitude == o.Magnitude &&
      this->Component == o.Component;
  }
};

class HvrInputMesh
{
public:
  /// Cells the copy could not use, by reason (for the warnings).
  struct SplitCounts
  {
    int64_t LowDim = 0, Unsupported = 0, BadIds = 0, Malformed = 0;
    int FirstUnsupported = -1;
  };

  /// Brings the copy up to date with `input` (may be null: an empty piece), the scalar array
  /// the mapper selected (`cellFlag` 1: cell data; `arrayName` the name it asked for, for the
  /// messages), which value of its tuples to render, and the volume's matrix. Errors and
  /// warnings are reported on `owner` (vtkErrorWithObjectMacro), once per change. Returns
  /// whether the copy can be rendered (an empty piece can; an input without usable scalars
  /// cannot, and then Mesh() is empty).
  bool Update(vtkObject* owner,
    vtkUnstructuredGridBase* input,
    vtkDataArray* scalars,
    int cellFlag,
    const HvrScalarSelection& selection,
    vtkMatrix4x4* matrix,
    const char* arrayName);

  /// Update() with the scalar array `mapper` selects on `input` (its ScalarMode,
  /// ArrayAccessMode, ArrayId and ArrayName), reporting on `mapper`; an error "No input to
  /// render." when `input` is null.
  bool Update(vtkAbstractVolumeMapper* mapper,
    vtkUnstructuredGridBase* input,
    const HvrScalarSelection& selection,
    vtkMatrix4x4* matrix);

  hvr::TetMesh Mesh() const;
  /// Finite scalar range of the copy; false if it has no finite scalar.
  bool ScalarRange(double range[2]) const;
  /// Seconds the last Update() spent rebuilding (0 when nothing changed).
  double RebuildSeconds() const { return this->Seconds; }

private:
  bool Changed(vtkUnstructuredGridBase* input,
    vtkDataArray* scalars,
    int cellFlag,
    const HvrScalarSelection& selection,
    const double matrix[16]) const;
  void Build(vtkObject* owner,
    vtkUnstructuredGridBase* input,
    vtkDataArray* scalars,
    const HvrScalarSelection& selection);
  void Clear();
  bool ReadInPlace(vtkUnstructuredGridBase* input,
    vtkDataArray* scalars,
    const HvrScalarSelection& selection);
  void Copy(vtkUnstructuredGridBase* input,
    vtkDataArray* scalars,
    const HvrScalarSelection& selection,
    SplitCounts& counts);
  void MovePoints();
  void ComputeRange();

  // What the copy was made from.
  vtkDataSet* Input = nullptr;
  vtkMTimeType InputTime = 0;
  vtkDataArray* ScalarArray = nullptr;
  vtkMTimeType ScalarTime = 0;
  int CellFlag = -1;
  HvrScalarSelection Selection;
  double Matrix[16] = { 0 };
  bool Built = false;

  bool Valid = false;
  hvr::TetMesh View; // the mesh the frame reads: VTK's arrays or the vectors below
  vtkSmartPointer<vtkDataArray> Held[3]; // VTK's arrays the view reads in place
  std::vector<double> Points;
  std::vector<int64_t> Tets;
  std::vector<float> Scalars;
  bool CellScalars = false;
  bool HasRange = false;
  double Range[2] = { 0, 1 };
  double Seconds = 0;
};

#endif
