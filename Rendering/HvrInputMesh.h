// The mapper's tetrahedral copy of its input (VTK glue): world-space points, tetrahedra (the
// input's hexahedra, voxels, wedges and pyramids split conformingly, HvrTetrahedralize.h) and
// one float scalar per point or cell (of a vector array: its magnitude or one component),
// rebuilt only when the input, the scalar array, the component selection or the volume's
// matrix change.
#ifndef HvrInputMesh_h
#define HvrInputMesh_h

#include "HvrMesh.h"
#include "vtkType.h" // for vtkMTimeType

#include <vector>

class vtkDataArray;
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
  std::vector<double> Points;
  std::vector<int64_t> Tets;
  std::vector<float> Scalars;
  bool CellScalars = false;
  bool HasRange = false;
  double Range[2] = { 0, 1 };
  double Seconds = 0;
};

#endif
