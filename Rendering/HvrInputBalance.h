// Pieces that are badly unbalanced among the ranks are redistributed once (VTK glue): a
// single file read by every rank of `mpiexec -n N pvbatch` leaves all cells on rank 0, and
// the frame then costs what one rank costs, or more. The ranks measure the imbalance of their
// cell counts and, where it is above a threshold (or always, or never, as the mapper's
// Redistribute says), move the cells with VTK's own vtkRedistributeDataSetFilter (a k-d tree
// of cell centres; each cell goes to exactly one rank, so no partial overlaps another). The
// result is kept and rendered frame after frame until the input changes on some rank. The
// picture does not depend on which rank holds which cell (the frame's partials are the same
// whatever the split), so it stays the same.
#ifndef HvrInputBalance_h
#define HvrInputBalance_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <string>

class vtkMultiProcessController;
class vtkObject;
class vtkUnstructuredGrid;
class vtkUnstructuredGridBase;

enum class HvrRedistribute
{
  Never,
  WhenUnbalanced,
  Always
};

/// What the balancing did for a frame (the statistics' "redistribution").
struct HvrBalanceReport
{
  std::string Mode = "never"; ///< "never", "when unbalanced" or "always"
  double Threshold = 0;       ///< the imbalance above which "when unbalanced" redistributes
  bool Available = true;      ///< false: VTK has no vtkRedistributeDataSetFilter
  bool Redistributed = false; ///< the frame renders the redistributed pieces
  bool RanThisFrame = false;  ///< the redistribution was made for this frame (else kept)
  double Seconds = 0;         ///< its time in this frame (0 when kept or not done)
  double ImbalanceBefore = 1; ///< most cells on a rank / the mean, of the input pieces
  double ImbalanceAfter = 1;  ///< of the pieces rendered
  long long CellsBefore = 0;  ///< this rank's input cells
  long long CellsAfter = 0;   ///< this rank's cells rendered
};

class HvrInputBalance
{
public:
  HvrInputBalance();
  ~HvrInputBalance();

  /// The piece this rank renders: `input` itself (may be null: an empty piece) or this rank's
  /// share of the redistributed mesh. Collective on `controller` when it has several
  /// processes: every rank calls it every frame, whatever its piece (one all-reduce when
  /// nothing changed; the redistribution itself when an input, the mode or the threshold
  /// changed on some rank and the pieces are to be redistributed). `threshold`: most cells
  /// on a rank over the mean above which WhenUnbalanced redistributes. Errors on `owner`.
  vtkUnstructuredGridBase* Piece(vtkObject* owner,
    vtkUnstructuredGridBase* input,
    vtkMultiProcessController* controller,
    HvrRedistribute mode,
    double threshold,
    HvrBalanceReport& report);

private:
  bool Known = false;
  vtkUnstructuredGridBase* Input = nullptr;
  vtkMTimeType InputTime = 0;
  HvrRedistribute Mode = HvrRedistribute::Never;
  double Threshold = 0;
  vtkSmartPointer<vtkUnstructuredGrid> Redistributed;
  HvrBalanceReport Last;
};

#endif
