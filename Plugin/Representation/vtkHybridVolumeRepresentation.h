/**
 * @class vtkHybridVolumeRepresentation
 * @brief ParaView representation "Hybrid Volume": vtkHybridUnstructuredVolumeMapper on the
 * data's own decomposition.
 *
 * Each rendering rank renders its own piece of the unstructured grid (or of the unstructured
 * leaves of a multiblock / partitioned collection, appended into one grid per rank) with the
 * hybrid distributed scheme, collectively; nothing is redistributed. The view is handed only
 * an outline of the local bounds, so vtkPVRenderView never moves the cells.
 *
 * In parallel (pvbatch/pvserver with more than one rank) every rank draws only the image
 * tiles it owns (premultiplied, disjoint) and IceT composites them: the representation asks
 * for ordered compositing (blend mode) with this rank's bounds as its region, which is exact
 * for disjoint tiles whatever order IceT picks. The mapper reports the bounds of the whole
 * mesh on every rank (reduced on each render request), so IceT and the renderer's culling
 * see the same visible prop on every rank and all ranks enter the collective frame together,
 * including ranks whose piece is empty.
 *
 * Coloring is the volume property shared with ParaView's Volume representation: the lookup
 * table (color), the scalar opacity function and ScalarOpacityUnitDistance of the colored
 * array. Without a colored array nothing is drawn (with a warning), as for Volume. Of an
 * array with several components the lookup table's vector mode and component are rendered
 * (Magnitude, X, Y, ... in the coloring combo box), as Volume passes them to its mappers.
 *
 * Interactive renders (vtkPVRenderView::InteractiveRender, while the user rotates, pans or
 * zooms, with or without LOD; ParaView marks them with a desired update rate of 5 frames a
 * second, still renders with 0.002) use InteractiveSamplesPerRay and, with
 * InteractiveImageReduction, a reduced image resolution chosen by the mapper to take about
 * InteractiveFrameTime (default: 1/5 s); the still render ParaView does when the interaction
 * ends is full quality. The ranks agree on the reduction (see the mapper).
 *
 * Progress: the mapper's progress through a render (its ProgressEvent, 0 to 1) is forwarded as
 * this representation's own ProgressEvent, with the progress text "Hybrid Volume render".
 * ParaView's vtkPVProgressHandler listens to the VTK objects of proxies (vtkSIProxy registers
 * them), so to the representation and not to its mapper; it reports only between
 * PrepareProgress and CleanupPendingProgress, which vtkSMViewProxy's still and interactive
 * renders call around the render, at most every 0.1 s in the GUI (1 s in pvbatch and
 * pvserver, vtkPVProgressHandler::ProgressInterval), and in parallel the root rank's only.
 * ParaView 5.11 never asks a render to abort (the view's render window has no AbortCheckEvent
 * observer, in the GUI or in pvbatch, and nothing in its API aborts a render; the GUI's
 * pqProgressManager filters mouse and key presses out during every render); the mapper
 * honours vtkRenderWindow::CheckAbortStatus for applications and scripts that ask.
 */
#ifndef vtkHybridVolumeRepresentation_h
#define vtkHybridVolumeRepresentation_h

#include "HybridVolumeRepresentationModule.h" // for export macro
#include "vtkNew.h"                           // for vtkNew
#include "vtkSmartPointer.h"                  // for vtkSmartPointer
#include "vtkUnstructuredGrid.h"              // for vtkNew<vtkUnstructuredGrid>
#include "vtkVolumeRepresentation.h"

#include <string> // for std::string

class vtkHybridUnstructuredVolumeMapper;

class HYBRIDVOLUMEREPRESENTATION_EXPORT vtkHybridVolumeRepresentation
  : public vtkVolumeRepresentation
{
public:
  static vtkHybridVolumeRepresentation* New();
  vtkTypeMacro(vtkHybridVolumeRepresentation, vtkVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request_type,
    vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  ///@{
  /** Forwarded to the mapper (see vtkHybridUnstructuredVolumeMapper). */
  void SetMode(int mode);
  int GetMode();
  void SetRedistribute(int mode);
  int GetRedistribute();
  void SetIntegrationMode(int mode);
  int GetIntegrationMode();
  void SetSamplesPerRay(int samples);
  int GetSamplesPerRay();
  /** Still renders choose their samples per ray from the scene (the mapper's SamplesPerRay 0)
   * for TargetError, given here in 1/255 (default 0.5). */
  vtkSetMacro(AutomaticSamples, bool);
  vtkGetMacro(AutomaticSamples, bool);
  void SetTargetError(double inSteps);
  double GetTargetError();
  void SetNumberOfThreads(int threads);
  int GetNumberOfThreads();
  void SetEarlyRayTerminationOpacity(double opacity);
  ///@}

  ///@{
  /**
   * Interactive renders (forwarded to the mapper): the most samples per ray (default 128;
   * with the reduction they follow it, SamplesPerRay / reduction, at least 16); whether the image
   * resolution is reduced to reach the frame time (InteractiveImageReduction, the mapper's
   * AutoAdjustSampleDistances, default on), the coarsest reduction (MaximumImageReduction: pixels
   * per ray across, default 8, range [1, 64]) and the frame time aimed at (InteractiveFrameTime in
   * seconds, default 0: the view's interactive rate, 0.2 s).
   */
  void SetInteractiveSamplesPerRay(int samples);
  int GetInteractiveSamplesPerRay();
  void SetInteractiveImageReduction(bool reduce);
  bool GetInteractiveImageReduction();
  void SetMaximumImageReduction(double distance);
  double GetMaximumImageReduction();
  void SetInteractiveFrameTime(double seconds);
  double GetInteractiveFrameTime();
  ///@}

  ///@{
  /**
   * Cell-size threshold of the hybrid mode: automatic (default) or the number of estimated
   * samples above which a cell is large (0: pure image order).
   */
  void SetAutomaticThreshold(bool automatic);
  vtkGetMacro(AutomaticThreshold, bool);
  void SetCellSizeThreshold(double threshold);
  vtkGetMacro(CellSizeThreshold, double);
  ///@}

  ///@{
  /**
   * Print the statistics table of every still render (phases, load imbalance, per rank) on
   * rank 0 through vtkOutputWindow (the GUI's Output Messages, or the terminal). Default off.
   */
  void SetLogStatistics(bool log);
  bool GetLogStatistics();
  ///@}

  ///@{
  /**
   * Styling > Opacity (the display's Opacity, shared with the Surface representation): a
   * global scale in [0, 1] of the scalar opacity function. Default 1: the function as it is.
   * With the opacity function's values taken as attenuation per ScalarOpacityUnitDistance
   * (see the mapper), a scale s is the same as the unit distance divided by s; 0 draws
   * nothing.
   */
  void SetOpacity(double opacity);
  vtkGetMacro(Opacity, double);
  ///@}

  /**
   * ScalarOpacityUnitDistance (shared with the Volume representation); the volume property
   * gets it divided by Opacity.
   */
  void SetScalarOpacityUnitDistance(double distance);

  /**
   * Lighting > Specular (shared with the Surface representation). Hybrid Volume does not
   * shade (no lighting of any kind): a value above 0 is warned about once when rendering.
   * Default 0.
   */
  void SetSpecular(double specular);

  /**
   * Statistics of the last render as JSON (see the mapper); on rank 0 they include the
   * parallel per-rank statistics and the load imbalance. Empty before the first render.
   */
  const char* GetLastFrameStatistics();

  /**
   * Human-readable statistics table of the last render: phases and counters, and in
   * parallel the per-rank table.
   */
  const char* GetLastFrameStatisticsTable();

  /**
   * One line on the last render (seconds, tetrahedra, samples, ranks, load imbalance; see
   * the mapper). Every frame's phases are also in vtkTimerLog (ParaView's Tools > Timer Log).
   */
  const char* GetLastFrameSummary();

  /** The mapper, for VTK-level access (statistics, last image). */
  vtkHybridUnstructuredVolumeMapper* GetMapper();

protected:
  vtkHybridVolumeRepresentation();
  ~vtkHybridVolumeRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

  /** Array selection, scalar mode, samples, threshold. */
  void UpdateMapperParameters();
  /**
   * Warns once (on rank 0) about display settings that this representation does not honour
   * (Specular, a separate opacity array).
   */
  void WarnAboutIgnoredSettings();
  /** EmptyGrid (no cells) carrying an empty array `name` (none when null). */
  void SetEmptyGridArray(const char* name, bool cells);
  /** Forwards the mapper's ProgressEvent as the representation's own (ParaView shows it). */
  void OnMapperProgress(vtkObject* caller, unsigned long event, void* callData);

  vtkNew<vtkHybridUnstructuredVolumeMapper> Mapper;
  vtkSmartPointer<vtkUnstructuredGrid> LocalGrid;
  vtkNew<vtkUnstructuredGrid> EmptyGrid;
  std::string EmptyGridArray = "-";
  int StillSamplesPerRay = 512;
  bool AutomaticSamples = false;
  bool AutomaticThreshold = true;
  double CellSizeThreshold = 1000;
  bool WarnedNoArray = false;
  bool WarnedMissingArray = false;
  double Opacity = 1;
  double UnitDistance = 1;
  double Specular = 0;
  bool WarnedSpecular = false;
  bool WarnedSeparateOpacity = false;
  std::string StatisticsTable;
  unsigned long MapperProgressTag = 0;

private:
  vtkHybridVolumeRepresentation(const vtkHybridVolumeRepresentation&) = delete;
  void operator=(const vtkHybridVolumeRepresentation&) = delete;
};

#endif
