# The presets that hybrid-render, the demo and the VTK tests share: the paper's camera positions
# and opacities, and ParaView colour-map files.
add_library(HybridVolumePresets STATIC
  HvrCameraPresets.cxx HvrTransferFunctionPresets.cxx HvrParaViewColorMap.cxx)
set_target_properties(HybridVolumePresets PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(HybridVolumePresets PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(HybridVolumePresets PUBLIC VTK::RenderingCore VTK::CommonDataModel
  PRIVATE VTK::jsoncpp)

# nlohmann-json (Debian: nlohmann-json3-dev) reads the mapper's statistics and writes them with
# hybrid-render's own members.
find_package(nlohmann_json 3 REQUIRED)

add_executable(hybrid-render hybrid-render.cxx
  HvrRenderOptions.cxx HvrMeshInput.cxx HvrMeshSplit.cxx HvrImageOutput.cxx
  HvrAccuracyStudy.cxx)
target_link_libraries(hybrid-render PRIVATE
  HybridVolume::Rendering HybridVolume::Filters HybridVolumePresets
  VTK::IOLegacy VTK::IOXML VTK::IOParallelXML VTK::IOImage VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2 VTK::RenderingUI VTK::InteractionStyle VTK::ParallelMPI
  VTK::FiltersExtraction VTK::FiltersCore VTK::IOExodus VTK::mpi nlohmann_json::nlohmann_json)
vtk_module_autoinit(TARGETS hybrid-render MODULES VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle VTK::RenderingUI)
install(TARGETS hybrid-render RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
