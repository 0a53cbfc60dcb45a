# GUI tests of the "Hybrid Volume" representation (the ParaView desktop application).
#
# HybridVolume.GUI.HybridVolumeRepresentation: paraview loads the plugin and plays
# HybridVolumeGUI.xml (Sources > Hybrid Volume > Enzo-like Mesh, Apply, the representation and
# coloring combo boxes, an opacity edit in the Color Map Editor's opacity table), and the
# render view's screenshots before and after the edit are compared with
# Data/Baseline/HybridVolumeGUI-before.png and HybridVolumeGUI.png.
# Tolerance 4/255 (max channel difference): the picture is deterministic (0 between runs
# here); the VTK-level regression images allow 2/255 for floating-point differences between
# compilers and CPUs, and the GUI adds 2/255 for the OpenGL blending of the ray-cast image over
# the background by another Mesa. The opacity edit changes the picture by ~40/255 and a third
# of its pixels: it must change it by more than 20/255 (and >= 5% of the pixels by > 8/255).
# Both are max channel differences (HybridVolumeImageDiff), which vtkRegressionTestImage's
# error cannot express (see Testing/Cxx/HybridVolumeImageDiff.cxx).
# Needs an X display: scripts/test.sh runs ctest under scripts/with-display.sh.

# Testing/CMakeLists.txt looks for paraview only after add_subdirectory(GUI).
find_program(PARAVIEW_EXECUTABLE paraview)
if (NOT PARAVIEW_EXECUTABLE)
  message(STATUS "paraview not found: no GUI tests")
  return ()
endif ()

add_test(NAME HybridVolume.GUI.HybridVolumeRepresentation
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/run-hybrid-volume-gui-test.sh"
    "${PARAVIEW_EXECUTABLE}" "$<TARGET_FILE_DIR:HybridVolume>" "$<TARGET_FILE:HybridVolumeImageDiff>"
    "${CMAKE_CURRENT_BINARY_DIR}/HybridVolumeRepresentation" "${PROJECT_SOURCE_DIR}/Data/Baseline"
    4 20)
set_tests_properties(HybridVolume.GUI.HybridVolumeRepresentation PROPERTIES
  LABELS gui TIMEOUT 400)
