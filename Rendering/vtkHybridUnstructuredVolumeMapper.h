/**
 * @class   vtkHybridUnstructuredVolumeMapper
 * @brief   Many-core ray-casting volume mapper for unstructured (tetrahedral) meshes.
 *
 * Samples the mesh along every pixel ray at SamplesPerRay equidistant view depths spanning
 * the depth range of the visible cells, composites the samples front to back through the
 * vtkVolumeProperty's colour (RGB or gray) and scalar-opacity functions, and blends the image
 * over what the renderer has already drawn, stopping rays at opaque geometry
 * (IntermixIntersectingGeometry). Cells are first assessed against the camera: those outside
 * the view frustum, and those whose scalar range maps to zero opacity, are skipped.
 *
 * Sampling is object order (cells are rasterized into per-pixel runs, in parallel over screen
 * tiles with vtkSMPTools) and runs of consecutive samples are squeezed into 24-byte partial
 * composites (colour, opacity, first and last sample), which are composited by depth (the
 * method of Binyahib and Childs, "Scalable Ray-Casted Volume Rendering"). Sample storage is
 * bounded per thread (TileSize^2 x ChunkDepth runs), independent of SamplesPerRay.
 *
 * Exactness:
 * - The scalar is interpolated linearly in world space inside each tetrahedron (so it is
 *   perspective correct).
 * - Opacity follows VTK's unstructured-grid ray integrators: the scalar opacity value a is
 *   an attenuation per ScalarOpacityUnitDistance u, so a sample standing for a ray segment
 *   of world length L has opacity 1 - exp(-a L / u); a homogeneous slab of thickness D gets
 *   1 - exp(-a D / u) whatever the number of samples.
 * - A sample lying exactly on a face (edge, vertex) shared by several cells is taken by
 *   exactly one of them (exact predicates with symbolic perturbation, independent of point
 *   numbering): no seams, gaps or double counting.
 *
 * Cells: tetrahedra natively; hexahedra and voxels (12 tets around a centre point), wedges (3)
 * and pyramids (2) are split so that neighbours agree on shared faces. 0D-2D cells are ignored
 * with one warning; other 3D types are skipped with a warning. Cells with point ids out of
 * range, non-finite coordinates or scalars, or zero volume are skipped and counted.
 *
 * Scalars: point or cell data, chosen as usual with ScalarMode and SelectScalarArray; one
 * component, or of a multi-component array its magnitude or one component (VectorMode, as in
 * vtkSmartVolumeMapper).
 *
 * Camera: the view is built from the camera's matrices as VTK's OpenGL mappers take them
 * (GetModelViewTransformMatrix, and GetProjectionTransformMatrix for the renderer's tiled
 * aspect ratio, over the renderer's part of the current tile), so all the camera puts into
 * them is honoured: position, focal point, view up, view angle (vertical or horizontal),
 * parallel projection and scale, clipping range, window centre, the tiles of a large image
 * (vtkRenderLargeImage, vtkWindowToImageFilter's scale, ParaView's screenshots and animations
 * saved at another resolution than the view's), an off-axis projection (screen corners, eye
 * position and separation, a turned screen), the left and right stereo eyes, a perspective
 * view shear, an explicit projection matrix of these kinds, a rigid ModelTransformMatrix or
 * UserViewTransform. A camera the renderer cannot take is refused with an error that says
 * what it is, and nothing is drawn: a model-view that is not a rotation and a translation (a
 * ModelTransformMatrix or UserViewTransform that scales or shears: scale the vtkVolume
 * instead), a parallel projection with a view shear or in stereo (oblique: VTK shears it), a
 * skewed projection, a degenerate camera. The camera may be inside the mesh: rays start at
 * the near plane. A tile of a large image is sampled over the depth range of the cells it
 * sees, so its samples lie at other depths than those of a direct render of the whole
 * picture: the two differ as two Riemann sums of the same integrals (measured at 512 samples
 * per ray: at most 2/255 on a few pixels; within 1/255 at 2048-8192).
 *
 * Threads: NumberOfThreads (0 = all). If the vtkSMPTools backend is the default Sequential
 * one and VTK_SMP_BACKEND_IN_USE is not set, the mapper runs its loops on the STDThread
 * backend (TBB where VTK has it) for the duration of a render; a backend the user chose
 * (environment variable or vtkSMPTools::SetBackend to a parallel backend) is kept.
 *
 * Every render records statistics (GetLastFrameStatistics: JSON with the per-phase times,
 * cell counts, samples, partials and peak sample storage; GetLastFrameSummary: one line) and
 * puts them into vtkTimerLog, which ParaView shows in Tools > Timer Log: an event
 * "Hybrid Volume: frame" (start and end of Render()) holding one inserted event per phase,
 * "Hybrid Volume: assess" and so on with the phase's seconds, then
 * "Hybrid Volume: summary: ..." (the summary line). Every rank logs its own phases.
 *
 * Progress and abort, as VTK's unstructured-grid volume mappers (ray cast, ZSweep) do them:
 * every frame invokes vtkCommand::ProgressEvent (vtkAlgorithm::UpdateProgress, call data a
 * double*): 0 when the frame starts, this rank's share of the work as it goes (between waves
 * of screen tiles while sampling, and at the frame's steps), and 1 once the frame is over
 * (drawn, aborted or failed). There is no StartEvent/EndEvent (on an algorithm those frame a
 * pipeline execution, not a render). Between the same waves the mapper asks the render
 * window's CheckAbortStatus(), which invokes vtkCommand::AbortCheckEvent (VTK limits it to
 * five times a second); an observer that calls SetAbortRender(1) stops the frame: nothing is
 * drawn, it is not an error, and the statistics say "aborted": true. The next render starts
 * afresh (vtkRenderWindow::Render resets AbortRender). In parallel an abort on one rank stops
 * the frame on every rank: the ranks agree after each sampling step, so every rank makes the
 * same collective calls and none waits for another. Through MPI the aborting rank also tells
 * the others at once, and they stop at their next check; with another controller they finish
 * the sampling step they are in first. Nothing is to be set for either; see
 * GetLastFrameAborted.
 *
 * Parallel rendering: with a controller of more than one process, Render() is collective
 * (every rank must call it for the same frame, with the same camera and viewport size). Each
 * rank's input is its own piece; pieces whose cell counts are badly unbalanced (a single file
 * read on rank 0) are redistributed once with vtkRedistributeDataSetFilter and kept until the
 * input changes (Redistribute). Mode ObjectOrder samples every
 * visible cell where it lives and sends the partials to the owners of the image tiles; Hybrid
 * (default) does so for small cells and sends large cells (with their vertices and scalars)
 * to the tile owners, who sample them in image order. Tiles are dealt by estimated work. The
 * scalar range of the transfer-function tables, the depth range and the clipping range are
 * reduced over the ranks so that every rank samples the same positions (ranks whose clipping
 * ranges differ, e.g. each reset to its own piece, all put the union into their projection's
 * depth mapping; ParaView gives every rank the same range). Each rank draws its
 * own tiles; the whole image is collected on rank 0 (ImageCollection). Statistics then hold
 * every rank's phase times (the paper's Table 3) and the load imbalance (slowest busy time /
 * average busy time, waiting excluded).
 *
 * @sa vtkUnstructuredGridVolumeRayCastMapper vtkProjectedTetrahedraMapper
 */

#ifndef vtkHybridUnstructuredVolumeMapper_h
#define vtkHybridUnstructuredVolumeMapper_h

#include "HybridVolumeRenderingModule.h" // For export macro
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory> // For std::unique_ptr

class vtkFloatArray;
class vtkMultiProcessController;
class vtkRenderWindow;
struct HvrFrameQuality;

class HYBRIDVOLUMERENDERING_EXPORT vtkHybridUnstructuredVolumeMapper
  : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkHybridUnstructuredVolumeMapper* New();
  vtkTypeMacro(vtkHybridUnstructuredVolumeMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Number of samples along every ray, spread evenly over the view-depth range of the
   * visible cells. Default 512: about one sample per pixel footprint across a mesh that fills
   * a 512-1024 pixel view, which keeps a 1M-cell frame interactive on a few cores while the
   * opacity stays exact for homogeneous regions; the paper's benchmarks use 1000.
   * 0 (AUTOMATIC_SAMPLES): chosen every frame from the scene, the fewest samples whose
   * estimated error stays within TargetError (the transfer function's steepest change over
   * the scalar change between samples, the attenuation, the visible depth range; the same
   * on every rank); the statistics report the choice and what bounded it.
   * Range [0, 1000000].
   */
  vtkSetClampMacro(SamplesPerRay, int, 0, 1000000);
  vtkGetMacro(SamplesPerRay, int);
  enum
  {
    AUTOMATIC_SAMPLES = 0
  };
  ///@}

  ///@{
  /**
   * The error automatic samples per ray aim at, in intensity units (1: full intensity) of a
   * pixel's colour and opacity. Default 0.5 / 255 (half an 8-bit step). Range [1e-6, 1].
   */
  vtkSetClampMacro(TargetError, double, 1e-6, 1.0);
  vtkGetMacro(TargetError, double);
  ///@}

  ///@{
  /**
   * Pixels between neighbouring rays (VTK's ray-cast convention): 1 (default) casts a ray
   * per pixel, 2 one per 2 x 2 pixels, and so on; the image of ceil(W / d) x ceil(H / d)
   * pixels covers the same view (window centre, tiles of a large image, off-axis projections
   * included) and is drawn stretched over the viewport (bilinear on one process, nearest in
   * parallel, where each rank draws only its own tiles). Used by still renders, and by
   * interactive ones as the finest distance. Range [1, 64].
   */
  vtkSetClampMacro(ImageSampleDistance, double, 1.0, 64.0);
  vtkGetMacro(ImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Interactive renders: a render is interactive when the render window's DesiredUpdateRate
   * is at least InteractiveUpdateRate (default 1, vtkSmartVolumeMapper's rule: VTK's
   * interactor asks for 15 frames a second while the user drags and 0.0001 after, ParaView's
   * interactive renders for 5 and its still renders 0.002). With AutoAdjustSampleDistances
   * (default on) an interactive render takes the finest image sample distance d in
   * [max(MinimumImageSampleDistance, ImageSampleDistance), MaximumImageSampleDistance]
   * (defaults 1 and 8) at which the last frame, scaled by rays x samples, would take
   * InteractiveFrameTime seconds (default 0: 1 / DesiredUpdateRate, 0.2 s in ParaView), and
   * SamplesPerRay / d samples per ray (the spacing along the rays follows the spacing across
   * them), at most InteractiveSamplesPerRay (default 128) and at least 16 (or
   * InteractiveSamplesPerRay if lower); see HvrInteractive.h for the model. Without it,
   * ImageSampleDistance and min(InteractiveSamplesPerRay, SamplesPerRay). The first
   * interactive render after still ones starts from the last still frame's cost, later ones
   * from their own. In parallel the ranks agree on the choice (every rank renders the same
   * image size and samples).
   */
  vtkSetClampMacro(InteractiveUpdateRate, double, 1.0e-10, 1.0e10);
  vtkGetMacro(InteractiveUpdateRate, double);
  vtkSetClampMacro(InteractiveSamplesPerRay, int, 1, 1000000);
  vtkGetMacro(InteractiveSamplesPerRay, int);
  vtkSetMacro(AutoAdjustSampleDistances, bool);
  vtkGetMacro(AutoAdjustSampleDistances, bool);
  vtkBooleanMacro(AutoAdjustSampleDistances, bool);
  vtkSetClampMacro(MinimumImageSampleDistance, double, 1.0, 64.0);
  vtkGetMacro(MinimumImageSampleDistance, double);
  vtkSetClampMacro(MaximumImageSampleDistance, double, 1.0, 64.0);
  vtkGetMacro(MaximumImageSampleDistance, double);
  vtkSetClampMacro(InteractiveFrameTime, double, 0.0, 1.0e6);
  vtkGetMacro(InteractiveFrameTime, double);
  ///@}

  ///@{
  /**
   * Whether the last render was interactive, and the image sample distance it used (also in
   * the statistics: "interactive", "image_sample_distance"; "image" is the size rendered,
   * "viewport" the size drawn).
   */
  bool GetLastFrameInteractive();
  double GetLastImageSampleDistance();
  ///@}

  ///@{
  /**
   * A ray stops once its accumulated opacity reaches this value (early ray termination).
   * Default 0.999 (the skipped contribution is at most 1/1000 of full intensity); 1 disables
   * it. Range [0, 1].
   */
  vtkSetClampMacro(EarlyRayTerminationOpacity, double, 0.0, 1.0);
  vtkGetMacro(EarlyRayTerminationOpacity, double);
  ///@}

  ///@{
  /**
   * Threads for the sampler and compositor. Default 0: as many as vtkSMPTools offers
   * (VTK_SMP_MAX_THREADS or the hardware). Range [0, 1024].
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /**
   * Stop rays at the depth of opaque geometry already rendered (reads the z-buffer).
   * Default on.
   */
  vtkSetMacro(IntermixIntersectingGeometry, vtkTypeBool);
  vtkGetMacro(IntermixIntersectingGeometry, vtkTypeBool);
  vtkBooleanMacro(IntermixIntersectingGeometry, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Entries of the transfer-function tables (colour and opacity are sampled at this many
   * equidistant scalars over the data range and interpolated linearly). Default 4096,
   * range [2, 1048576].
   */
  vtkSetClampMacro(TransferFunctionTableSize, int, 2, 1048576);
  vtkGetMacro(TransferFunctionTableSize, int);
  ///@}

  enum IntegrationModeType
  {
    SAMPLED = 0,
    EXACT = 1
  };
  ///@{
  /**
   * How a ray's colour is computed. SAMPLED (default): SamplesPerRay samples through the
   * transfer function, composited front to back (the paper's method). EXACT: every piece of
   * the ray through a cell is integrated in closed form (the scalar is linear along it and the
   * transfer function piecewise linear in the scalar: split at its breakpoints, each piece
   * integrated exactly), at a cost per cell piece, whatever SamplesPerRay; the breakpoints are
   * the colour and opacity functions' own nodes when they are piecewise linear in RGB (RGB
   * colour space, no midpoint or sharpness), else the TransferFunctionTableSize table's
   * entries. Same convention as SAMPLED (opacity per ScalarOpacityUnitDistance), which
   * converges to it as SamplesPerRay grows.
   */
  vtkSetClampMacro(IntegrationMode, int, SAMPLED, EXACT);
  vtkGetMacro(IntegrationMode, int);
  void SetIntegrationModeToSampled() { this->SetIntegrationMode(SAMPLED); }
  void SetIntegrationModeToExact() { this->SetIntegrationMode(EXACT); }
  ///@}

  ///@{
  /**
   * Screen tile edge (pixels) and depth chunk (samples) of the sampler's bricks; sample
   * storage per thread is bounded by TileSize^2 x ChunkDepth runs. Defaults 32 and 128.
   */
  vtkSetClampMacro(TileSize, int, 4, 256);
  vtkGetMacro(TileSize, int);
  vtkSetClampMacro(ChunkDepth, int, 1, 65536);
  vtkGetMacro(ChunkDepth, int);
  ///@}

  enum VectorModeType
  {
    DISABLED = -1,
    MAGNITUDE = 0,
    COMPONENT = 1
  };
  ///@{
  /**
   * What is rendered of a scalar array with several components (the names and values of
   * vtkSmartVolumeMapper's VectorMode): DISABLED (default) renders one-component arrays only
   * (another is an error and nothing is drawn); MAGNITUDE the Euclidean norm of the
   * components, computed in double; COMPONENT the component VectorComponent (0-based, default
   * 0; one the array does not have is an error). A one-component array is rendered as it is
   * in every mode (as vtkScalarsToColors maps it). The transfer functions are sampled over the
   * range of what is rendered. ParaView's representation sets these from the lookup table's
   * VectorMode and VectorComponent (the coloring combo box's Magnitude, X, Y, Z).
   */
  vtkSetClampMacro(VectorMode, int, DISABLED, COMPONENT);
  vtkGetMacro(VectorMode, int);
  void SetVectorModeToDisabled() { this->SetVectorMode(DISABLED); }
  void SetVectorModeToMagnitude() { this->SetVectorMode(MAGNITUDE); }
  void SetVectorModeToComponent() { this->SetVectorMode(COMPONENT); }
  vtkSetClampMacro(VectorComponent, int, 0, VTK_INT_MAX);
  vtkGetMacro(VectorComponent, int);
  ///@}

  /**
   * Statistics of the last render as a JSON object, the same on one process and on N:
   * total_seconds, phases (this rank: setup, the frame's steps assess, classify,
   * assign_tiles, sample_small_cells, exchange_large_cells, sample_large_cells,
   * exchange_partials, composite, collect, statistics, then draw), prepare_seconds (input
   * conversion, only when the input changed), cells {total, culled_frustum, culled_opacity,
   * invalid, visible, small, large, sampled}, samples, segments, partials, exact_tests,
   * terminated_rays, peak_sample_bytes, image [W, H] (rendered), viewport [W, H] (drawn over),
   * interactive, image_sample_distance, samples_per_ray, depth_range, mode,
   * ranks, load_imbalance, bytes_sent, threshold, per_rank [...] (every rank's steps and
   * counters, the paper's Table 3), threads, smp_backend, exchange ("mpi" or "pairwise": how
   * the ranks' messages travelled, see ExchangeThroughMPI; "none" on one process), aborted
   * (true when the render window's abort check stopped the frame: then nothing was drawn, and
   * the phases and counts are those of the work done until then). Counts are sums over the
   * ranks.
   */
  const char* GetLastFrameStatistics();

  ///@{
  /** Scalar summaries of the last render. */
  double GetLastFrameSeconds();
  vtkIdType GetLastNumberOfSamples();
  vtkIdType GetLastNumberOfPartials();
  ///@}

  ///@{
  /**
   * Whether the last render was stopped by the render window's abort check
   * (vtkRenderWindow::CheckAbortStatus, asked between waves of screen tiles while sampling; in
   * parallel, on any rank). Such a frame draws nothing and is not an error; GetLastImage is
   * then empty. Default (before any render, and after a frame that ran to its end): false.
   * Progress (ProgressEvent, 0 to 1) is reported by every render; neither needs a setting.
   */
  bool GetLastFrameAborted();
  ///@}

  /**
   * Copies the last rendered image (before blending into the window): premultiplied RGBA
   * floats, 4 components, W x H tuples, row 0 at the bottom of the viewport. Empty after an
   * aborted frame.
   */
  void GetLastImage(vtkFloatArray* out);

  /**
   * Human-readable table of the last render's phases and counters.
   */
  const char* GetLastFrameStatisticsTable();

  /**
   * One line on the last render: seconds, tetrahedra (and how many were sampled), samples,
   * image size, ranks and load imbalance, then ", aborted" if it was. Empty before the first
   * render.
   */
  const char* GetLastFrameSummary();

  ///@{
  /**
   * When on, every render prints its statistics table (and, in parallel, the per-rank table)
   * on rank 0 through vtkOutputWindow. Default off (the timer log has the phases of every
   * frame, GetLastFrameSummary the last one).
   */
  vtkSetMacro(LogStatistics, bool);
  vtkGetMacro(LogStatistics, bool);
  vtkBooleanMacro(LogStatistics, bool);
  ///@}

  ///@{
  /**
   * The processes that render together. Default: vtkMultiProcessController's global
   * controller (serial rendering if there is none or it has one process).
   */
  void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  enum
  {
    OBJECT_ORDER = 0,
    HYBRID = 1
  };
  ///@{
  /**
   * Parallel scheme: OBJECT_ORDER (the baseline) or HYBRID (default).
   */
  vtkSetClampMacro(Mode, int, OBJECT_ORDER, HYBRID);
  vtkGetMacro(Mode, int);
  void SetModeToObjectOrder() { this->SetMode(OBJECT_ORDER); }
  void SetModeToHybrid() { this->SetMode(HYBRID); }
  ///@}

  ///@{
  /**
   * Hybrid mode: a cell is large when it covers more than this many estimated samples
   * (screen bounding box x depth samples). Negative (default -1): automatic, from a cost
   * model of samples per rank against bytes to send, choosing object order unless the
   * hybrid scheme is clearly cheaper. 0: every cell is large (pure image order); VTK_DOUBLE_MAX:
   * none is (identical to object order).
   */
  vtkSetMacro(Threshold, double);
  vtkGetMacro(Threshold, double);
  ///@}

  ///@{
  /**
   * How the direct-send exchanges of a parallel frame (large cells, partials) travel. On
   * (default): through MPI's non-blocking sends when the controller is a vtkMPIController and
   * the mapper was built with MPI (HYBRID_VOLUME_USE_MPI and VTK::ParallelMPI); with another
   * controller, or without MPI, the exchanges are pairwise whatever this setting. Off: pair by
   * pair with the blocking sends of any vtkMultiProcessController, in one global order of
   * pairs, which is the path taken against a VTK without MPI. Both give the same image; the
   * statistics' "exchange" says which ran.
   */
  vtkSetMacro(ExchangeThroughMPI, bool);
  vtkGetMacro(ExchangeThroughMPI, bool);
  vtkBooleanMacro(ExchangeThroughMPI, bool);
  ///@}

  enum
  {
    REDISTRIBUTE_NEVER = 0,
    REDISTRIBUTE_WHEN_UNBALANCED = 1,
    REDISTRIBUTE_ALWAYS = 2
  };
  ///@{
  /**
   * Whether the ranks' pieces are moved before they are rendered in parallel (no effect on one
   * process). WHEN_UNBALANCED (default): when the most cells on a rank exceed
   * RedistributeImbalance times the mean (a single file read by every rank leaves all its
   * cells on rank 0: imbalance N on N ranks); ALWAYS: whatever the counts; NEVER: each rank
   * renders its own piece. The cells are moved by VTK's vtkRedistributeDataSetFilter (a k-d
   * tree of cell centres, each cell to exactly one rank: 2^k regions, so on 3 ranks one rank
   * gets two) once, collectively, and the result is rendered frame after frame until the
   * input, this setting or the threshold changes on some rank. The picture is the same (it
   * does not depend on which rank holds a cell); the statistics' "redistribution" says what
   * was done and its time, which is reported with the input's preparation, apart from the
   * frame. Needs VTK::FiltersParallelDIY2 (else unbalanced pieces are warned about and rendered
   * as they are).
   */
  vtkSetClampMacro(Redistribute, int, REDISTRIBUTE_NEVER, REDISTRIBUTE_ALWAYS);
  vtkGetMacro(Redistribute, int);
  ///@}

  ///@{
  /**
   * Most cells on a rank over the mean above which WHEN_UNBALANCED redistributes; default 1.5,
   * at least 1.
   */
  vtkSetClampMacro(RedistributeImbalance, double, 1.0, VTK_DOUBLE_MAX);
  vtkGetMacro(RedistributeImbalance, double);
  ///@}

  enum
  {
    COLLECT_ON_ROOT = 0,
    COLLECT_ON_ALL = 1,
    COLLECT_NONE = 2
  };
  ///@{
  /**
   * Where the whole image is assembled: on rank 0 (default), on all ranks, or nowhere. A rank
   * that does not receive the whole image draws its own tiles (for an outer compositor such
   * as IceT, COLLECT_NONE).
   */
  vtkSetClampMacro(ImageCollection, int, COLLECT_ON_ROOT, COLLECT_NONE);
  vtkGetMacro(ImageCollection, int);
  ///@}

  ///@{
  /**
   * Bounds of the whole distributed mesh once known (after UpdateGlobalBounds() or a parallel
   * render), else of this rank's piece. Reporting the same bounds on every rank keeps VTK's
   * frustum culling from skipping the mapper on ranks whose piece is empty or out of view,
   * which would leave the other ranks waiting in the collective render.
   */
  double* GetBounds() VTK_SIZEHINT(6) override;
  void GetBounds(double bounds[6]) override { this->Superclass::GetBounds(bounds); }
  ///@}

  /**
   * Collective: reduces the bounds of all ranks' pieces (call it on every rank before the
   * first render when some pieces may be empty or outside the view).
   */
  void UpdateGlobalBounds();

  /**
   * Per-rank statistics table of the last render, in the shape of the paper's Table 3 (one
   * column per rank; one column on one process).
   */
  const char* GetLastParallelStatisticsTable();

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow*) override;

  /**
   * Renders `vol` as the renderer's active camera sees it into an image of width x height
   * pixels without OpenGL: no render window, X server or OpenGL context is needed (batch
   * jobs on cluster nodes without X; hybrid-render uses it). The camera's projection is taken
   * for the aspect width / height. Nothing is drawn: the image is kept for GetLastImage()
   * (premultiplied RGBA floats, row 0 at the bottom, on the collecting rank; compose it over
   * a background yourself). The frame is a still one (no interactive reduction) and has no
   * opaque geometry (there is no z-buffer). If the renderer has a render window, its
   * CheckAbortStatus() is asked between waves of tiles as in Render(); its OpenGL is never
   * touched. Statistics, progress events and the parallel rules are those of Render()
   * (collective on the controller). Returns false if no image was made (an error, reported,
   * or an abort).
   */
  bool RenderImage(vtkRenderer* ren, vtkVolume* vol, int width, int height);

protected:
  vtkHybridUnstructuredVolumeMapper();
  ~vtkHybridUnstructuredVolumeMapper() override;

  int SamplesPerRay = 512;
  double TargetError = 0.5 / 255;
  double ImageSampleDistance = 1;
  double InteractiveUpdateRate = 1;
  int InteractiveSamplesPerRay = 128;
  bool AutoAdjustSampleDistances = true;
  double MinimumImageSampleDistance = 1;
  double MaximumImageSampleDistance = 8;
  double InteractiveFrameTime = 0;
  int VectorMode = DISABLED;
  int VectorComponent = 0;
  double EarlyRayTerminationOpacity = 0.999;
  int NumberOfThreads = 0;
  vtkTypeBool IntermixIntersectingGeometry = 1;
  int TransferFunctionTableSize = 4096;
  int TileSize = 32;
  int ChunkDepth = 128;
  int IntegrationMode = SAMPLED;
  vtkMultiProcessController* Controller = nullptr;
  int Mode = HYBRID;
  double Threshold = -1;
  int ImageCollection = COLLECT_ON_ROOT;
  int Redistribute = REDISTRIBUTE_WHEN_UNBALANCED;
  double RedistributeImbalance = 1.5;
  bool ExchangeThroughMPI = true;
  bool LogStatistics = false;
  double GlobalBounds[6] = { 1, -1, 1, -1, 1, -1 };
  bool HasGlobalBounds = false;

private:
  vtkHybridUnstructuredVolumeMapper(const vtkHybridUnstructuredVolumeMapper&) = delete;
  void operator=(const vtkHybridUnstructuredVolumeMapper&) = delete;

  // The steps of Render().
  /** Brings the input mesh up to date; false if it cannot be rendered. */
  bool UpdateInput(vtkVolume* vol, bool parallel);
  struct FrameTarget;
  /** A frame for `target` (Render's viewport drawn with OpenGL, or RenderImage's image). */
  bool RenderTarget(vtkRenderer* ren, vtkVolume* vol, const FrameTarget& target);
  struct FrameSetup;
  bool SetUpFrame(vtkRenderer* ren,
    vtkVolume* vol,
    const FrameTarget& target,
    bool parallel,
    FrameSetup& setup);
  /** The frame's options from the mapper's settings. */
  void SetFrameOptions(FrameSetup& setup);
  bool RunFrame(const FrameSetup& setup, bool parallel);
  void DrawImage(vtkRenderer* ren, int width, int height, bool smooth);
  /** Still or interactive, image sample distance, samples (collective in parallel). */
  HvrFrameQuality ChooseFrameQuality(vtkRenderWindow* window, bool parallel);
  void ReportFrame(double startSeconds);

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
