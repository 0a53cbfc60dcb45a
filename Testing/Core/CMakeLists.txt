find_package(GTest REQUIRED)
add_executable(HybridVolumeCoreTests
  TestDistributed.cxx
  TestAutoSamples.cxx
  TestExact.cxx
  TestExactIntegral.cxx
  TestExtremes.cxx
  TestInteractive.cxx
  TestKernels.cxx
  TestPartials.cxx
  TestPredicates.cxx
  TestSampler.cxx
  TestTetrahedralize.cxx)
target_link_libraries(HybridVolumeCoreTests PRIVATE HybridVolume::Core GTest::gtest GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(HybridVolumeCoreTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
