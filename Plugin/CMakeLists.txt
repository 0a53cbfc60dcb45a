# ParaView plugin glue: builds the VTK modules (Rendering, Filters) and exposes the
# Enzo-like source. The "Hybrid Volume" representation is added by a later change.
paraview_add_plugin(HybridVolume
  VERSION "0.1"
  # Proxy documentation needs Qt's xmlpatterns, which the SDK does not bring.
  XML_DOCUMENTATION OFF
  MODULES HybridVolume::Rendering HybridVolume::Filters
  MODULE_FILES
    "${CMAKE_SOURCE_DIR}/Rendering/vtk.module"
    "${CMAKE_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML HybridVolumeSources.xml)
