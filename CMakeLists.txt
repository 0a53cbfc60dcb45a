cmake_minimum_required(VERSION 3.16)
# C is needed by ParaView's FindHDF5.
project(HybridVolume VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(BUILD_SHARED_LIBS "Build shared libraries (the plugin must be shared)" ON)
option(BUILD_TESTING "Build the tests" ON)
option(HYBRID_VOLUME_ASAN "Build with AddressSanitizer and UBSan" OFF)
option(HYBRID_VOLUME_USE_MPI "Use MPI's non-blocking sends for the direct-send exchanges (when VTK has ParallelMPI)" ON)

if (HYBRID_VOLUME_ASAN)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif ()

find_package(ParaView 5.11 REQUIRED)
# Statistics are written as JSON (Debian: nlohmann-json3-dev, header only).
find_package(nlohmann_json 3 REQUIRED)
# SIMD with run-time dispatch (Debian: libhwy-dev).
find_package(hwy REQUIRED)
# oneTBB behind the core's ParallelFor seam (Debian: libtbb-dev), optional.
find_package(TBB QUIET)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

if (BUILD_TESTING)
  enable_testing()
  include(CTest)
endif ()

# The algorithm, in plain C++.
add_subdirectory(Rendering/Core)

# The VTK modules (Rendering, Filters) are built by the ParaView plugin, declared by the
# top-level paraview.plugin (the project's layout: Plugin, Filters, Rendering, Testing, Data,
# CMakeLists.txt, paraview.plugin, README.md). ParaView 5.11's paraview_plugin_build adds the
# directory of each scanned paraview.plugin as a subdirectory, which for ours would be this
# one; so the plugin's CMake code lives in Plugin/ and, after the scan, the file's recorded
# location (ParaViewPlugin.cmake's property _paraview_plugin_<name>_file, read only for its
# directory) points there.
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/paraview.plugin"
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)
set_property(GLOBAL PROPERTY _paraview_plugin_HybridVolume_file
  "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin")
paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-plugins"
  PLUGINS ${plugins}
  AUTOLOAD ${plugins})

add_subdirectory(Apps)

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
