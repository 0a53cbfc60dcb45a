# The algorithm in plain C++ (no VTK, OpenGL or MPI types): sampler, partial composites,
# compositor, camera/screen mapping, exact predicates, cell splitting.
set(_hvr_core_sources
  HvrAssess.cxx
  HvrAutoSamples.cxx
  HvrCompositor.cxx
  HvrCostModel.cxx
  HvrExactIntegral.cxx
  HvrExactKernel.cxx
  HvrFrame.cxx
  HvrInteractive.cxx
  HvrParallel.cxx
  HvrPredicates.cxx
  HvrRasterize.cxx
  HvrRasterizeSIMD.cxx
  HvrSampleKernel.cxx
  HvrSampler.cxx
  HvrStatistics.cxx
  HvrTetrahedralize.cxx
  HvrTiles.cxx
  HvrTransferFunction.cxx
  HvrView.cxx
  HvrWire.cxx)

add_library(HybridVolumeCore STATIC ${_hvr_core_sources})
add_library(HybridVolume::Core ALIAS HybridVolumeCore)
set_target_properties(HybridVolumeCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(HybridVolumeCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_features(HybridVolumeCore PUBLIC cxx_std_17)
find_package(Threads REQUIRED)
target_link_libraries(HybridVolumeCore PUBLIC Threads::Threads nlohmann_json::nlohmann_json)
# SIMD kernels: Google Highway (Debian libhwy-dev), compiled for several instruction sets and
# dispatched at run time, so the default build runs on any x86-64 (and builds on aarch64).
target_link_libraries(HybridVolumeCore PRIVATE hwy::hwy)
# oneTBB (Debian libtbb-dev) behind the ParallelFor seam, measured against vtkSMPTools'
# STDThread backend (docs/BENCHMARK-SPEED.md); optional.
if (TARGET TBB::tbb)
  target_link_libraries(HybridVolumeCore PRIVATE TBB::tbb)
  target_compile_definitions(HybridVolumeCore PRIVATE HVR_USE_TBB=1)
else ()
  target_compile_definitions(HybridVolumeCore PRIVATE HVR_USE_TBB=0)
endif ()
# The exactness arguments (predicate error bounds, bit-identical sample positions on every
# process) assume plain IEEE double arithmetic: no fused multiply-add contraction.
target_compile_options(HybridVolumeCore PRIVATE -ffp-contract=off)
