#include "vtkHybridVolumeStatistics.h"

#include "vtkHybridVolumeRepresentation.h"
#include "vtkObjectFactory.h"
#include "vtkWeakPointer.h"

vtkStandardNewMacro(vtkHybridVolumeStatistics);

namespace
{
vtkWeakPointer<vtkHybridVolumeRepresentation>& LastRendered()
{
  static vtkWeakPointer<vtkHybridVolumeRepresentation> last;
  return last;
}
}

void vtkHybridVolumeStatistics::SetLastRendered(vtkHybridVolumeRepresentation* representation)
{
  LastRendered() = representation;
}

const char* vtkHybridVolumeStatistics::GetLastFrameStatistics()
{
  vtkHybridVolumeRepresentation* r = LastRendered();
  this->JSON = r && r->GetLastFrameStatistics() ? r->GetLastFrameStatistics() : "";
  return this->JSON.c_str();
}

const char* vtkHybridVolumeStatistics::GetLastFrameStatisticsTable()
{
  vtkHybridVolumeRepresentation* r = LastRendered();
  this->Table = r ? r->GetLastFrameStatisticsTable() : "";
  return this->Table.c_str();
}

const char* vtkHybridVolumeStatistics::GetLastFrameSummary()
{
  vtkHybridVolumeRepresentation* r = LastRendered();
  this->Summary = r ? r->GetLastFrameSummary() : "";
  return this->Summary.c_str();
}

void vtkHybridVolumeStatistics::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "LastRendered: " << static_cast<void*>(LastRendered().GetPointer()) << "\n";
}
