vtk_module_add_module(HybridVolume::Rendering
  CLASSES vtkHybridUnstructuredVolumeMapper
  SOURCES HvrControllerCommunicator.cxx HvrFrameAgreement.cxx HvrFrameObservers.cxx
    HvrFrameQuality.cxx HvrFrameReport.cxx HvrFrameRun.cxx HvrFrameSetup.cxx HvrImageDraw.cxx
    HvrInputBalance.cxx HvrInputMesh.cxx
  PRIVATE_HEADERS HvrControllerCommunicator.h HvrFrameAgreement.h HvrFrameObservers.h
    HvrFrameQuality.h HvrFrameReport.h HvrFrameRun.h HvrFrameSetup.h HvrImageDraw.h
    HvrInputBalance.h HvrInputMesh.h)
# The algorithm is plain C++ in Rendering/Core; this module is the VTK glue around it.
vtk_module_link(HybridVolume::Rendering PRIVATE HybridVolume::Core)
# MPI is optional: without VTK::ParallelMPI (or with HYBRID_VOLUME_USE_MPI off) the
# distributed frame exchanges through any vtkMultiProcessController, pair by pair.
if (TARGET VTK::ParallelMPI AND HYBRID_VOLUME_USE_MPI)
  vtk_module_definitions(HybridVolume::Rendering PRIVATE HVR_USE_MPI=1)
else ()
  vtk_module_definitions(HybridVolume::Rendering PRIVATE HVR_USE_MPI=0)
endif ()
# Unbalanced pieces are redistributed with vtkRedistributeDataSetFilter where VTK has it.
if (TARGET VTK::FiltersParallelDIY2)
  vtk_module_definitions(HybridVolume::Rendering PRIVATE HVR_HAVE_REDISTRIBUTE=1)
else ()
  vtk_module_definitions(HybridVolume::Rendering PRIVATE HVR_HAVE_REDISTRIBUTE=0)
endif ()
