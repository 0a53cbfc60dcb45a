/**
 * @class vtkHybridVolumeStatistics
 * @brief Statistics of the last frame rendered by a "Hybrid Volume" representation in this
 * process, for clients that cannot reach the representation's server-side object.
 *
 * A representation's information properties are read from its client-side object, which in
 * client-server mode never renders; this object lives on the render server only (proxy
 * misc/HybridVolumeStatistics), so reading its properties asks the server's rank 0, which
 * holds the per-rank statistics and the load imbalance of the last frame.
 */
#ifndef vtkHybridVolumeStatistics_h
#define vtkHybridVolumeStatistics_h

#include "HybridVolumeRepresentationModule.h" // for export macro
#include "vtkObject.h"

#include <string> // for std::string

class vtkHybridVolumeRepresentation;

class HYBRIDVOLUMEREPRESENTATION_EXPORT vtkHybridVolumeStatistics : public vtkObject
{
public:
  static vtkHybridVolumeStatistics* New();
  vtkTypeMacro(vtkHybridVolumeStatistics, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** JSON statistics of the last frame (empty before any Hybrid Volume frame). */
  const char* GetLastFrameStatistics();
  /** The same as tables (frame phases and counters; per rank in parallel). */
  const char* GetLastFrameStatisticsTable();
  /** The same in one line (seconds, tetrahedra, samples, ranks, load imbalance). */
  const char* GetLastFrameSummary();

  /** Called by a representation that is about to render. */
  static void SetLastRendered(vtkHybridVolumeRepresentation* representation);

protected:
  vtkHybridVolumeStatistics() = default;
  ~vtkHybridVolumeStatistics() override = default;

private:
  std::string JSON;
  std::string Table;
  std::string Summary;
  vtkHybridVolumeStatistics(const vtkHybridVolumeStatistics&) = delete;
  void operator=(const vtkHybridVolumeStatistics&) = delete;
};

#endif
