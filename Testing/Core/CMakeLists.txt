find_package(GTest REQUIRED)
add_executable(HybridVolumeCoreTests
  TestDistributed.cxx
  TestHybridBalancing.cxx
  TestAutoSamples.cxx
  TestCellTypes.cxx
  TestExact.cxx
  TestExactIntegral.cxx
  TestExtremes.cxx
  TestInteractive.cxx
  TestKernels.cxx
  TestPartials.cxx
  TestPredicates.cxx
  TestSampler.cxx
  TestTetrahedralize.cxx)
# HvrCellBlocks.h: meshes and exact answers shared with the mapper's tests (Testing/Cxx).
target_include_directories(HybridVolumeCoreTests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../Common")
target_link_libraries(HybridVolumeCoreTests PRIVATE HybridVolume::Core GTest::gtest GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(HybridVolumeCoreTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
