# ParaView plugin glue: builds the VTK modules (Rendering, Filters, and the ParaView
# representation module) and exposes the Enzo-like source and the "Hybrid Volume"
# representation type of unstructured grids.
paraview_add_plugin(HybridVolume
  VERSION "0.1"
  # Proxy documentation needs Qt's xmlpatterns, which the SDK does not bring.
  XML_DOCUMENTATION OFF
  MODULES HybridVolume::Rendering HybridVolume::Filters HybridVolume::Representation
  MODULE_FILES
    "${CMAKE_SOURCE_DIR}/Rendering/vtk.module"
    "${CMAKE_SOURCE_DIR}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  SERVER_MANAGER_XML HybridVolumeSources.xml HybridVolumeRepresentation.xml)
