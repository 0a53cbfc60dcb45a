vtk_module_add_module(HybridVolume::Rendering
  CLASSES vtkHybridUnstructuredVolumeMapper
  SOURCES HvrImageDraw.cxx
  PRIVATE_HEADERS HvrImageDraw.h)
# The algorithm is plain C++ in Rendering/Core; this module is the VTK glue around it.
vtk_module_link(HybridVolume::Rendering PRIVATE HybridVolume::Core)
