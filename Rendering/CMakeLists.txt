vtk_module_add_module(HybridVolume::Rendering
  CLASSES vtkHybridUnstructuredVolumeMapper)
# The algorithm is plain C++ in Rendering/Core; this module is the VTK glue around it.
vtk_module_link(HybridVolume::Rendering PRIVATE HybridVolume::Core)
