# VTK-level tests of the mapper (they need an OpenGL context: ctest runs under Xvfb when
# there is no display, see scripts/test.sh). Each TestX.cxx exposes int TestX(int, char*[]).
set(_hvr_vtk_tests
  TestMapperBlockAccuracy
  TestCellTypesThroughTheMapper
  TestAgreementWithVTK
  TestRegressionImages
  TestOpaqueGeometry
  TestOpaqueGeometryPerspective
  TestBadInput
  TestExtremeInput
  TestVTKIntegratorConventions
  TestThreads
  TestCameraProjections
  TestProgressAndAbort
  TestInteractiveRendering
  TestRenderImage)
set(_hvr_test_sources)
foreach (_t IN LISTS _hvr_vtk_tests)
  list(APPEND _hvr_test_sources ${_t}.cxx)
endforeach ()
create_test_sourcelist(_hvr_driver HybridVolumeRenderTests.cxx ${_hvr_test_sources})
add_executable(HybridVolumeRenderTests ${_hvr_driver} HvrVTKTestUtilities.cxx)
# HvrCellBlocks.h: meshes and exact answers shared with the core's tests.
target_include_directories(HybridVolumeRenderTests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Common")
target_link_libraries(HybridVolumeRenderTests PRIVATE
  HybridVolume::Rendering HybridVolume::Filters HybridVolume::Core HybridVolumePresets
  VTK::RenderingCore VTK::RenderingVolume VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::FiltersSources VTK::FiltersCore VTK::FiltersHybrid VTK::IOImage VTK::IOXML VTK::IOLegacy VTK::ImagingCore
  VTK::TestingRendering VTK::InteractionStyle VTK::RenderingUI)
vtk_module_autoinit(TARGETS HybridVolumeRenderTests MODULES VTK::RenderingOpenGL2
  VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle VTK::RenderingUI)

set(_hvr_baselines "${PROJECT_SOURCE_DIR}/Data/Baseline")
set(_hvr_temp "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${_hvr_temp}")
foreach (_t IN LISTS _hvr_vtk_tests)
  add_test(NAME HybridVolume.${_t}
    COMMAND HybridVolumeRenderTests ${_t} -B "${_hvr_baselines}" -T "${_hvr_temp}")
  set_tests_properties(HybridVolume.${_t} PROPERTIES LABELS vtk TIMEOUT 600)
endforeach ()

# The user's backend choice must be kept.
add_test(NAME HybridVolume.TestThreads.UserBackend
  COMMAND HybridVolumeRenderTests TestThreads --expect-backend Sequential
    -B "${_hvr_baselines}" -T "${_hvr_temp}")
set_tests_properties(HybridVolume.TestThreads.UserBackend PROPERTIES LABELS vtk
  ENVIRONMENT "VTK_SMP_BACKEND_IN_USE=Sequential")

add_executable(HybridVolumeImageDiff HybridVolumeImageDiff.cxx)
target_link_libraries(HybridVolumeImageDiff PRIVATE VTK::IOImage VTK::CommonDataModel)

# Ranks whose clipping ranges differ (each reset to its own piece) render the picture of one
# process with the union of the ranges (mpiexec -n 2).
find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
if (TARGET VTK::ParallelMPI AND MPIEXEC_EXECUTABLE)
  add_executable(HybridVolumeParallelClippingRangeTest TestParallelClippingRange.cxx
    HvrVTKTestUtilities.cxx)
  target_include_directories(HybridVolumeParallelClippingRangeTest PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(HybridVolumeParallelClippingRangeTest PRIVATE
    HybridVolume::Rendering HybridVolume::Filters VTK::RenderingCore VTK::RenderingVolume
    VTK::RenderingOpenGL2 VTK::IOImage VTK::ImagingCore VTK::ParallelMPI)
  vtk_module_autoinit(TARGETS HybridVolumeParallelClippingRangeTest MODULES
    VTK::RenderingOpenGL2)
  add_test(NAME HybridVolume.MPI.ClippingRanges.2
    COMMAND "${MPIEXEC_EXECUTABLE}" -n 2 --oversubscribe
      $<TARGET_FILE:HybridVolumeParallelClippingRangeTest> -T "${_hvr_temp}")
  set_tests_properties(HybridVolume.MPI.ClippingRanges.2 PROPERTIES LABELS "vtk;mpi"
    TIMEOUT 300 RUN_SERIAL ON
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
    PASS_REGULAR_EXPRESSION "TestParallelClippingRange: ok")
endif ()
