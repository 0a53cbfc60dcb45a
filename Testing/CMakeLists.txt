add_subdirectory(Core)
add_subdirectory(Cxx)
add_subdirectory(GUI)

# ---- Style: every C/C++ source is formatted as .clang-format says (not found: the test fails).
find_program(CLANG_FORMAT_EXECUTABLE NAMES clang-format clang-format-14)
add_test(NAME HybridVolume.Style.ClangFormat
  COMMAND "${CMAKE_COMMAND}" "-DCLANG_FORMAT=${CLANG_FORMAT_EXECUTABLE}"
    -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${PROJECT_BINARY_DIR}
    -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckClangFormat.cmake")
set_tests_properties(HybridVolume.Style.ClangFormat PROPERTIES LABELS style TIMEOUT 300)

# ---- Generated sources: the exact integral's coefficient tables are the generator's output.
find_program(HVR_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME HybridVolume.Style.GeneratedTables
  COMMAND "${CMAKE_COMMAND}" -DPYTHON=${HVR_SYSTEM_PYTHON}
    -DGENERATOR=${PROJECT_SOURCE_DIR}/scripts/gen_exact_integral_tables.py
    -DFILE=${PROJECT_SOURCE_DIR}/Rendering/Core/HvrExactIntegralTables.inc
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/HvrExactIntegralTables.inc
    -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckGeneratedTables.cmake")
set_tests_properties(HybridVolume.Style.GeneratedTables PROPERTIES LABELS style TIMEOUT 120)

# ---- The ParaView plugin: loads in pvbatch and in the GUI.
set(_hvr_plugin "$<TARGET_FILE:HybridVolume>")
find_program(PVBATCH_EXECUTABLE pvbatch)
find_program(PARAVIEW_EXECUTABLE paraview)
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
if (PVBATCH_EXECUTABLE)
  add_test(NAME HybridVolume.PluginLoad.pvbatch
    COMMAND "${PVBATCH_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginLoad.py" "${_hvr_plugin}")
  set_tests_properties(HybridVolume.PluginLoad.pvbatch PROPERTIES LABELS plugin
    PASS_REGULAR_EXPRESSION "TestPluginLoad: ok" TIMEOUT 300)
  # pvbatch started with PV_PLUGIN_PATH, running the example, which is also given the plugin's
  # file: no "Plugin load failed" (a second load of the same file) and the scene renders.
  add_test(NAME HybridVolume.PluginLoad.pvbatch.PluginPath
    COMMAND "${PVBATCH_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch/render_hybrid_volume.py"
      --plugin "${_hvr_plugin}" --cells 6000 --size 64 64 --samples 64)
  set_tests_properties(HybridVolume.PluginLoad.pvbatch.PluginPath PROPERTIES LABELS plugin TIMEOUT 300
    ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:HybridVolume>"
    PASS_REGULAR_EXPRESSION "rendered 6000 cells" FAIL_REGULAR_EXPRESSION "Plugin load failed|ERR\\|")
endif ()
# The example takes hybrid-render's --size WxH as well as W H, and refuses other forms.
if (PVBATCH_EXECUTABLE)
  set(_hvr_example "${PROJECT_SOURCE_DIR}/Examples/pvbatch/render_hybrid_volume.py")
  add_test(NAME HybridVolume.Example.Size.WxH
    COMMAND "${PVBATCH_EXECUTABLE}" "${_hvr_example}" --plugin "${_hvr_plugin}" --cells 6000
      --samples 32 --size 64x48)
  add_test(NAME HybridVolume.Example.Size.W_H
    COMMAND "${PVBATCH_EXECUTABLE}" "${_hvr_example}" --plugin "${_hvr_plugin}" --cells 6000
      --samples 32 --size 64 48)
  set_tests_properties(HybridVolume.Example.Size.WxH HybridVolume.Example.Size.W_H PROPERTIES
    LABELS plugin TIMEOUT 300 PASS_REGULAR_EXPRESSION "rendered 6000 cells, Hybrid Volume, 64 x 48")
  add_test(NAME HybridVolume.Example.Size.Bad
    COMMAND "${PVBATCH_EXECUTABLE}" "${_hvr_example}" --plugin "${_hvr_plugin}" --cells 6000
      --size 64by48)
  set_tests_properties(HybridVolume.Example.Size.Bad PROPERTIES LABELS plugin TIMEOUT 300
    PASS_REGULAR_EXPRESSION "--size: expected WxH or W H \\(positive integers\\), got '64by48'")
endif ()
if (PARAVIEW_EXECUTABLE)
  add_test(NAME HybridVolume.PluginLoad.GUI
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run-gui-test.sh" "$<TARGET_FILE_DIR:HybridVolume>" HybridVolume
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginGUI.py" "${CMAKE_CURRENT_BINARY_DIR}/gui-marker.txt")
  set_tests_properties(HybridVolume.PluginLoad.GUI PROPERTIES LABELS plugin TIMEOUT 400)
  # In the desktop application a long render's progress reaches the session's progress
  # handler (what drives the progress bar), and the view window has no abort observer.
  add_test(NAME HybridVolume.Progress.GUI
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run-gui-test.sh" "$<TARGET_FILE_DIR:HybridVolume>" HybridVolume
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestProgressGUI.py" "${CMAKE_CURRENT_BINARY_DIR}/progress-gui-marker.txt")
  set_tests_properties(HybridVolume.Progress.GUI PROPERTIES LABELS "plugin;gui" TIMEOUT 400)
  # A mouse drag in the desktop application's view renders reduced interactive frames on
  # small data (no LOD), and the release a full-quality still frame.
  add_test(NAME HybridVolume.Interactive.GUI
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run-gui-test.sh" "$<TARGET_FILE_DIR:HybridVolume>" HybridVolume
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestInteractiveGUI.py" "${CMAKE_CURRENT_BINARY_DIR}/interactive-gui-marker.txt")
  set_tests_properties(HybridVolume.Interactive.GUI PROPERTIES LABELS "plugin;gui" TIMEOUT 400)
endif ()

# ---- hybrid-render, the command-line program.
set(_hvr_cli "$<TARGET_FILE:hybrid-render>")
set(_hvr_out "${CMAKE_CURRENT_BINARY_DIR}/cli")
file(MAKE_DIRECTORY "${_hvr_out}")
add_test(NAME HybridVolume.CLI.Help COMMAND hybrid-render --help)
set_tests_properties(HybridVolume.CLI.Help PROPERTIES PASS_REGULAR_EXPRESSION "--dataset enzo")
foreach (_bad
    "UnknownFlag|--bogus|unknown option"
    "NoData|--size;10x10|exactly one of --dataset"
    "BadSize|--dataset;enzo;--size;10by10|expected WxH"
    "BadSamples|--dataset;enzo;--samples;0|must be an integer"
    "TooManySamples|--dataset;enzo;--samples;1000001|must be an integer in .1, 1000000."
    "BadPreset|--dataset;enzo;--tf;opaque|unknown preset"
    "BadCamera|--dataset;enzo;--camera;sideways|unknown preset"
    "MissingFile|--input;/nonexistent/mesh.vtu|cannot open input file"
    "BadExtension|--input;${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt|unsupported file type"
    "BadVector|--dataset;enzo;--camera-position;1,2;--focal-point;0,0,0|expected 3"
    "BadExchange|--dataset;enzo;--exchange;tcp|--exchange: expected mpi or pairwise"
    "BadImageType|--dataset;enzo;--output;out.gif|unknown image type of 'out.gif'"
    "MissingOutputFolder|--dataset;enzo;--cells;2000;--size;16x16;--output;/nonexistent/dir/x.png|--output: the folder '/nonexistent/dir' does not exist"
    "BadTargetError|--dataset;enzo;--samples;auto;--target-error;2/1|--target-error: expected a value in"
    "BadStudy|--dataset;enzo;--accuracy-study;exact,fast|--accuracy-study: expected a comma-separated list"
    "MissingStatsFolder|--dataset;enzo;--cells;2000;--size;16x16;--stats;/nonexistent/dir/s.json|--stats: the folder '/nonexistent/dir' does not exist")
  string(REPLACE "|" ";" _parts "${_bad}")
  list(GET _parts 0 _name)
  list(GET _parts -1 _regex)
  list(REMOVE_AT _parts 0 -1)
  add_test(NAME HybridVolume.CLI.${_name} COMMAND hybrid-render ${_parts})
  # Bad input: a clear message on stderr and a non-zero exit (WILL_FAIL inverts the exit code).
  set_tests_properties(HybridVolume.CLI.${_name} PROPERTIES WILL_FAIL ON LABELS cli)
  add_test(NAME HybridVolume.CLI.${_name}.Message COMMAND hybrid-render ${_parts})
  set_tests_properties(HybridVolume.CLI.${_name}.Message PROPERTIES
    PASS_REGULAR_EXPRESSION "${_regex}" LABELS cli)
endforeach ()
# The speed-accuracy study of a scene: its 32-sample row holds the errors of a direct
# --samples 32 float image against a direct exact one (computed by the test), the exact row
# none, the automatic one says what bounded its samples. And the options that shape the
# picture, by what they promise in it (Testing/Python/TestCLIOptions.py says how each is
# checked): --background, --colormap with --unit-distance and an explicit orthographic camera
# (closed form), the --camera presets (the pixels whose rays meet the mesh's box), the --tf
# presets (optical depths in the ratio of their opacity peaks).
foreach (_case "AccuracyStudy|study" "Option.Background|background" "Option.Colormap|colormap"
    "Option.Camera|camera" "Option.TF|tf")
  string(REPLACE "|" ";" _p "${_case}")
  list(GET _p 0 _n)
  list(GET _p 1 _c)
  add_test(NAME HybridVolume.CLI.${_n}
    COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestCLIOptions.py"
      "${_hvr_cli}" "${_hvr_out}/options-${_c}" ${_c})
  set_tests_properties(HybridVolume.CLI.${_n} PROPERTIES LABELS cli TIMEOUT 300
    PASS_REGULAR_EXPRESSION "TestCLIOptions ${_c}: ok" FAIL_REGULAR_EXPRESSION "FAIL")
endforeach ()
# Every pixel of a frame of the Enzo-like scene, exact and sampled, against a brute-force
# integration written in the test (numpy: rays from vtkCamera, barycentric interpolation in
# each tetrahedron, the transfer function from its control points); see the script's header for
# the tolerances and the sampled mode's bound.
add_test(NAME HybridVolume.CLI.EnzoBruteForce
  COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestEnzoBruteForce.py"
    "${_hvr_cli}" "${_hvr_plugin}" "${_hvr_out}/brute-force")
set_tests_properties(HybridVolume.CLI.EnzoBruteForce PROPERTIES LABELS "cli;accuracy" TIMEOUT 300
  PASS_REGULAR_EXPRESSION "TestEnzoBruteForce: ok" FAIL_REGULAR_EXPRESSION "FAIL")
add_test(NAME HybridVolume.CLI.Render
  COMMAND "${CMAKE_COMMAND}" -DCLI=${_hvr_cli} -DOUT=${_hvr_out}
    -DPVPYTHON=${PVPYTHON_EXECUTABLE} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
    -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckCLI.cmake")
set_tests_properties(HybridVolume.CLI.Render PROPERTIES LABELS cli TIMEOUT 600)

# Input files: those hybrid-render reads (appended data, raw, base64 or compressed, .pvtu) and
# those it refuses, each with the reason (not the old "appended data fails" hint).
add_test(NAME HybridVolume.CLI.Inputs.Write
  COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/WriteCLIInputs.py"
    "${_hvr_out}/inputs")
set_tests_properties(HybridVolume.CLI.Inputs.Write PROPERTIES LABELS cli
  FIXTURES_SETUP cli_inputs PASS_REGULAR_EXPRESSION "WriteCLIInputs: ok")
# hvr_cli_case(NAME ok|fail REGEX ARGS...): stdout (ok) or stderr (fail) matches REGEX, and
# nothing printed blames "appended data" (or matches HVR_CLI_NOT when set).
function(hvr_cli_case name expect regex)
  string(REPLACE ";" "|" _args "${ARGN}")
  set(_not "appended data")
  if (DEFINED HVR_CLI_NOT)
    set(_not "${HVR_CLI_NOT}")
  endif ()
  add_test(NAME HybridVolume.CLI.${name}
    COMMAND "${CMAKE_COMMAND}" -DCLI=${_hvr_cli} "-DARGS=${_args}" -DEXPECT=${expect}
      "-DMATCH=${regex}" "-DNOT_MATCH=${_not}" -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckCLIRun.cmake")
  set_tests_properties(HybridVolume.CLI.${name} PROPERTIES LABELS cli TIMEOUT 300
    FIXTURES_REQUIRED cli_inputs)
endfunction()
set(_in "${_hvr_out}/inputs")
set(_small --size;24x24;--samples;16;--threads;2)
foreach (_case
    "raw|appended-raw.vtu|2560 (input )?cells"
    "base64|appended-base64.vtu|2560 (input )?cells"
    "zlib|appended-zlib.vtu|2560 (input )?cells"
    "lz4|appended-lz4.vtu|2560 (input )?cells"
    "raw-98k|appended-raw-98k.vtu|98415 (input )?cells")
  string(REPLACE "|" ";" _p "${_case}")
  list(GET _p 0 _n)
  list(GET _p 1 _f)
  list(GET _p 2 _re)
  hvr_cli_case(Appended.${_n} ok "${_re}" --input "${_in}/${_f}" ${_small})
endforeach ()
# The .pvtu's two pieces split the 2560 tetrahedra (WriteCLIInputs.py checks that they are
# disjoint): read together they are the grid once, and no partial composites overlap (a cell
# in both pieces would be composited twice, and the mapper warns).
set(HVR_CLI_NOT "appended data|overlapped")
hvr_cli_case(Appended.pvtu ok "2560 input cells \\(2560 tetrahedra rendered\\)"
  --input "${_in}/appended.pvtu" ${_small})
unset(HVR_CLI_NOT)
foreach (_case
    "NotXML|not-xml.vtu|is not a VTK XML file"
    "Empty|empty.vtu|is empty"
    "SurfaceAsVtu|surface.vtu|is a VTK XML PolyData file.*not an unstructured grid"
    "ImageAsVtu|image.vtu|is a VTK XML ImageData file.*not an unstructured grid"
    "Truncated|truncated.vtu|data is truncated or corrupt.*Read 0 of"
    "BrokenXML|broken-xml.vtu|XML is not well formed.*unclosed token"
    "CorruptZlib|corrupt-zlib.vtu|data is truncated or corrupt.*Zlib error"
    "NoCells|no-cells.vtu|4 points but no cells"
    "MissingPiece|missing-piece.pvtu|piece 1 of .*missing-piece_1.vtu.*cannot be opened"
    "LegacySurface|legacy-surface.vtk|is not a legacy VTK unstructured grid: it is a legacy VTK polydata"
    "XMLAsLegacy|xml-named.vtk|is not a legacy VTK file.*it is a VTK XML file")
  string(REPLACE "|" ";" _p "${_case}")
  list(GET _p 0 _n)
  list(GET _p 1 _f)
  list(GET _p 2 _re)
  hvr_cli_case(BadFile.${_n} fail "${_re}" --input "${_in}/${_f}" ${_small})
endforeach ()
# The other formats (Exodus II, collections whose blocks are merged) and the array choice.
foreach (_case
    "Exodus.e|mesh.e|rendering point array 'temperature'.*2560 (input )?cells"
    "Exodus.exo|mesh.exo|rendering point array 'temperature'"
    "Multiblock|two-blocks.vtm|merged 2 blocks.*5120 (input )?cells"
    "MultiblockMixed|mixed.vtm|left out of .* 1 vtkPolyData.*2560 (input )?cells"
    "PartitionedDataSet|parts.vtpd|merged 2 blocks.*5120 (input )?cells"
    "ArrayActive|appended-raw.vtu|rendering point array 'temperature' \\(the active scalars\\)"
    "ArrayNotAnId|arrays.vtu|rendering point array 'density'.*skipped ids, GlobalNodeId"
    "ArrayCellField|cell-field.vtu|rendering cell array 'pressure'")
  string(REPLACE "|" ";" _p "${_case}")
  list(GET _p 0 _n)
  list(GET _p 1 _f)
  list(GET _p 2 _re)
  hvr_cli_case(Format.${_n} ok "${_re}" --input "${_in}/${_f}" ${_small})
endforeach ()
hvr_cli_case(Format.ExodusCellArray ok "mesh.e" --input "${_in}/mesh.e" --array ObjectId
  --cell-data ${_small})
foreach (_case
    "NotExodus|not-exodus.e|is not an Exodus II file"
    "OnlySurfaces|surfaces.vtm|holds no unstructured grid with cells.*2 vtkPolyData"
    "MissingBlock|missing-block.vtm|block 1 of .*gone_1.vtu.*cannot be opened"
    "OnlyIds|ids-only.vtu|no point or cell array to render.*ids, vtkOriginalCellIds")
  string(REPLACE "|" ";" _p "${_case}")
  list(GET _p 0 _n)
  list(GET _p 1 _f)
  list(GET _p 2 _re)
  hvr_cli_case(BadFile.${_n} fail "${_re}" --input "${_in}/${_f}" ${_small})
endforeach ()
hvr_cli_case(BadFile.CellArrayAsPoint fail "no point array named 'pressure'.*add --cell-data"
  --input "${_in}/cell-field.vtu" --array pressure ${_small})
# The summary line: input cells vs the tetrahedra the mapper renders (64 voxels split), and
# on one process the mode the JSON reports, with mode/threshold said to have no effect.
# voxels.vtu is the 5^3-point image of WriteCLIInputs.py as voxels: 4^3 = 64 cells, each split
# into 12 tetrahedra around an added centre point (HvrTetrahedralize.h): exactly 768.
math(EXPR _hvr_voxel_tets "4 * 4 * 4 * 12")
hvr_cli_case(Summary.HexCells ok "64 input cells \\(${_hvr_voxel_tets} tetrahedra rendered\\)"
  --input "${_in}/voxels.vtu" ${_small})
set(HVR_CLI_NOT "mode serial")
hvr_cli_case(Summary.OneProcessMode ok
  "1 rank, mode hybrid \\(mode and threshold have no effect on one process\\)"
  --dataset enzo --cells 2000 ${_small})
unset(HVR_CLI_NOT)
# --component: a vector array's magnitude or component against the value precomputed, and the
# bad uses of it.
add_test(NAME HybridVolume.CLI.Component
  COMMAND "${CMAKE_COMMAND}" -DCLI=${_hvr_cli} -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff>
    -DIN=${_in}/vectors.vtu -DOUT=${_hvr_out}/component
    -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckCLIComponent.cmake")
set_tests_properties(HybridVolume.CLI.Component PROPERTIES LABELS cli TIMEOUT 300
  FIXTURES_REQUIRED cli_inputs)
hvr_cli_case(Component.NeedsComponent fail
  "array 'vel' has 3 components; choose one with --component N \\(0 to 2\\) or --component magnitude"
  --input "${_in}/vectors.vtu" --array vel ${_small})
hvr_cli_case(Component.OutOfRange fail "--component 3: array 'vel' has 3 components \\(0 to 2\\)"
  --input "${_in}/vectors.vtu" --array vel --component 3 ${_small})
hvr_cli_case(Component.NotANumber fail "--component: expected a component number .* got 'y'"
  --input "${_in}/vectors.vtu" --array vel --component y ${_small})
hvr_cli_case(Component.NeedsArray fail "--component needs --array NAME"
  --input "${_in}/vectors.vtu" --component 0 ${_small})
hvr_cli_case(Component.OtherMapper fail "--component works with --mapper hybrid only"
  --input "${_in}/vectors.vtu" --array vel --component 0 --mapper bunyk ${_small})
# No X server: the CLI renders without a window (DISPLAY unset), on 1 and 2 ranks.
add_test(NAME HybridVolume.CLI.NoDisplay
  COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:hybrid-render>
    -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff> -DOUT=${_hvr_out}
    -DBASELINE=${PROJECT_SOURCE_DIR}/Data/Baseline/HybridEnzo-zoom-out.png
    -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckCLINoDisplay.cmake")
set_tests_properties(HybridVolume.CLI.NoDisplay PROPERTIES LABELS cli TIMEOUT 300)
add_test(NAME HybridVolume.CLI.HelpNoAppendedClaim COMMAND hybrid-render --help)
set_tests_properties(HybridVolume.CLI.HelpNoAppendedClaim PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "--input FILE" FAIL_REGULAR_EXPRESSION "appended")

# ---- The distributed scheme through MPI (mpiexec -n 1..4; oversubscribed on small machines).
find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
if (MPIEXEC_EXECUTABLE)
  add_test(NAME HybridVolume.MPI.NoDisplay.2
    COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:hybrid-render>
      -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff> -DOUT=${_hvr_out}
      -DBASELINE=${PROJECT_SOURCE_DIR}/Data/Baseline/HybridEnzo-zoom-out.png
      -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DN=2
      -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckCLINoDisplay.cmake")
  set_tests_properties(HybridVolume.MPI.NoDisplay.2 PROPERTIES LABELS mpi TIMEOUT 300 RUN_SERIAL ON)
  add_test(NAME HybridVolume.MPI.Meshes
    COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/WriteTestMeshes.py"
      "${CMAKE_CURRENT_BINARY_DIR}/mpi/meshes")
  set_tests_properties(HybridVolume.MPI.Meshes PROPERTIES FIXTURES_SETUP mpi_meshes LABELS mpi)
  # The exchange path of a default parallel frame: MPI's non-blocking sends when the mapper is
  # built with MPI (as Rendering/CMakeLists.txt decides), else pair by pair.
  if (TARGET VTK::ParallelMPI AND HYBRID_VOLUME_USE_MPI)
    set(_exchange mpi)
  else ()
    set(_exchange pairwise)
  endif ()
  # Unbalanced pieces (one file on rank 0) redistributed once, balanced ones left alone.
  foreach (_n 2 3)
    add_test(NAME HybridVolume.MPI.Redistribute.${_n}
      COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:hybrid-render>
        -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DN=${_n}
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/redistribute-${_n}
        -DMESH=${CMAKE_CURRENT_BINARY_DIR}/mpi/meshes/mesh.vtu
        -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckMPIRedistribute.cmake")
    set_tests_properties(HybridVolume.MPI.Redistribute.${_n} PROPERTIES LABELS mpi TIMEOUT 600
      RUN_SERIAL ON FIXTURES_REQUIRED mpi_meshes)
  endforeach ()
  # N ranks with the default exchange, and 3 ranks exchanging pair by pair with blocking sends
  # (--exchange pairwise: the path of a VTK without MPI, run through the MPI controller).
  foreach (_case "1|1|" "2|2|" "3|3|" "4|4|" "3.Pairwise|3|pairwise")
    string(REPLACE "|" ";" _parts "${_case}")
    list(GET _parts 0 _name)
    list(GET _parts 1 _n)
    list(GET _parts 2 _force)
    add_test(NAME HybridVolume.MPI.SameImage.${_name}
      COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:hybrid-render>
        -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DN=${_n}
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/${_name}
        -DMESH=${CMAKE_CURRENT_BINARY_DIR}/mpi/meshes/mesh.vtu
        -DEXCHANGE_EXPECTED=${_exchange} -DEXCHANGE=${_force}
        -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckMPI.cmake")
    set_tests_properties(HybridVolume.MPI.SameImage.${_name} PROPERTIES LABELS mpi TIMEOUT 900
      RUN_SERIAL ON FIXTURES_REQUIRED mpi_meshes)
  endforeach ()
  # The exact integration mode (and the sampled one beside it) on 1..4 ranks: the picture of
  # one process in object order and hybrid mode.
  foreach (_n 1 2 3 4)
    add_test(NAME HybridVolume.MPI.Exact.${_n}
      COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:hybrid-render>
        -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DN=${_n}
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/exact-${_n}
        -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckMPIExact.cmake")
    set_tests_properties(HybridVolume.MPI.Exact.${_n} PROPERTIES LABELS mpi TIMEOUT 300
      RUN_SERIAL ON)
  endforeach ()
  # An abort on one rank (root or not) stops the frame on every rank without a hang, and the
  # next frame is whole (hybrid-render's hidden --test-abort-rank).
  foreach (_case "2|0" "3|1")
    string(REPLACE "|" ";" _parts "${_case}")
    list(GET _parts 0 _n)
    list(GET _parts 1 _r)
    add_test(NAME HybridVolume.MPI.AbortOnOneRank.${_n}.${_r}
      COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:hybrid-render>
        -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DN=${_n}
        -DR=${_r} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/abort-${_n}-${_r}
        -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckMPIAbort.cmake")
    set_tests_properties(HybridVolume.MPI.AbortOnOneRank.${_n}.${_r} PROPERTIES
      LABELS "mpi;cli" TIMEOUT 300 RUN_SERIAL ON)
  endforeach ()
  # Automatic samples on 2 ranks: the pilot frames and the root's choice are collective (no
  # hang), the choice is one process's, and every rank samples the chosen depths (the picture
  # is the serial one at the reported samples per ray; CheckMPIAutoSamples.cmake).
  add_test(NAME HybridVolume.MPI.AutoSamples.2
    COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:hybrid-render>
      -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/auto-samples
      -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckMPIAutoSamples.cmake")
  set_tests_properties(HybridVolume.MPI.AutoSamples.2 PROPERTIES LABELS "mpi;cli" TIMEOUT 300
    RUN_SERIAL ON)
endif ()

# ---- The "Hybrid Volume" representation in pvbatch: serial (with baselines), then 2 and 4
# ranks against serial. The parallel runs need the serial pictures (fixture).
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  foreach (_n 1 2 4)
    add_test(NAME HybridVolume.PVBatch.${_n}
      COMMAND "${CMAKE_COMMAND}" -DPVBATCH=${PVBATCH_EXECUTABLE} -DMPIEXEC=${MPIEXEC_EXECUTABLE}
        -DEXAMPLE=${PROJECT_SOURCE_DIR}/Examples/pvbatch/render_hybrid_volume.py
        -DPLUGIN=${_hvr_plugin} -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff>
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pvbatch -DBASELINES=${PROJECT_SOURCE_DIR}/Data/Baseline
        -DN=${_n} -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckPVBatch.cmake")
    set_tests_properties(HybridVolume.PVBatch.${_n} PROPERTIES LABELS "plugin;mpi" TIMEOUT 900
      RUN_SERIAL ON)
    if (_n EQUAL 1)
      set_tests_properties(HybridVolume.PVBatch.${_n} PROPERTIES FIXTURES_SETUP pvbatch_serial)
    else ()
      set_tests_properties(HybridVolume.PVBatch.${_n} PROPERTIES FIXTURES_REQUIRED pvbatch_serial)
    endif ()
  endforeach ()
endif ()

# ---- The representation's properties (pvbatch), and client-server (mpiexec -n 2 pvserver).
if (PVBATCH_EXECUTABLE)
  add_test(NAME HybridVolume.Representation.Properties
    COMMAND "${PVBATCH_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestRepresentationProperties.py"
      "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch" "${CMAKE_CURRENT_BINARY_DIR}/properties")
  set_tests_properties(HybridVolume.Representation.Properties PROPERTIES LABELS plugin
    PASS_REGULAR_EXPRESSION "TestRepresentationProperties: ok" TIMEOUT 400)
  # Integration = Exact with an opaque sphere inside a constant block: against the closed form
  # per pixel and against sampled at 4000 samples per ray (TestExactOpaque.py says why).
  add_test(NAME HybridVolume.Representation.ExactOpaque
    COMMAND "${PVBATCH_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestExactOpaque.py"
      "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch" "${CMAKE_CURRENT_BINARY_DIR}/exact-opaque")
  set_tests_properties(HybridVolume.Representation.ExactOpaque PROPERTIES LABELS plugin
    PASS_REGULAR_EXPRESSION "TestExactOpaque: ok" FAIL_REGULAR_EXPRESSION "FAIL " TIMEOUT 300)
endif ()
# Vector arrays (Magnitude, X, Z of a 3-component array) against the same mesh with the value
# precomputed as a 1-component array; serial and on 2 ranks.
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  foreach (_n 1 2)
    if (_n EQUAL 1)
      set(_launch "${PVBATCH_EXECUTABLE}")
    else ()
      set(_launch "${MPIEXEC_EXECUTABLE}" -n ${_n} --oversubscribe "${PVBATCH_EXECUTABLE}")
    endif ()
    add_test(NAME HybridVolume.Representation.VectorArrays.${_n}
      COMMAND ${_launch} "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestVectorArrays.py"
        "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch" "${CMAKE_CURRENT_BINARY_DIR}/vectors-${_n}")
    set_tests_properties(HybridVolume.Representation.VectorArrays.${_n} PROPERTIES
      LABELS "plugin;mpi" TIMEOUT 400 RUN_SERIAL ON
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;LP_NUM_THREADS=0"
      PASS_REGULAR_EXPRESSION "TestVectorArrays: ok" FAIL_REGULAR_EXPRESSION "ERR\\|")
  endforeach ()
endif ()
# Screenshots and animations saved at another resolution than the view's (ParaView renders
# them in tiles through the camera's window centre) against direct renders at that size:
# serial (2x, 3x, a non-integer ratio, a 2-frame animation) and on 2 ranks (the non-integer
# ratio and the animation).
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  foreach (_n 1 2)
    if (_n EQUAL 1)
      set(_launch "${PVBATCH_EXECUTABLE}")
      set(_cases "2x,3x,noninteger,animation")
    else ()
      set(_launch "${MPIEXEC_EXECUTABLE}" -n ${_n} --oversubscribe "${PVBATCH_EXECUTABLE}")
      set(_cases "noninteger,animation")
    endif ()
    add_test(NAME HybridVolume.Representation.ScreenshotResolution.${_n}
      COMMAND ${_launch} "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestScreenshotResolution.py"
        "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch"
        "${CMAKE_CURRENT_BINARY_DIR}/screenshot-resolution-${_n}" ${_cases})
    set_tests_properties(HybridVolume.Representation.ScreenshotResolution.${_n} PROPERTIES
      LABELS "plugin;mpi" TIMEOUT 400 RUN_SERIAL ON
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;LP_NUM_THREADS=0"
      PASS_REGULAR_EXPRESSION "TestScreenshotResolution: ok" FAIL_REGULAR_EXPRESSION "ERR\\|")
  endforeach ()
endif ()
# The statistics in ParaView's timer log (every phase of every rank) and the one-line summary
# from Python; serial and on 2 ranks.
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  foreach (_n 1 2)
    if (_n EQUAL 1)
      set(_launch "${PVBATCH_EXECUTABLE}")
    else ()
      set(_launch "${MPIEXEC_EXECUTABLE}" -n ${_n} --oversubscribe "${PVBATCH_EXECUTABLE}")
    endif ()
    add_test(NAME HybridVolume.Representation.Statistics.${_n}
      COMMAND ${_launch} "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestStatistics.py"
        "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch" ${_n})
    set_tests_properties(HybridVolume.Representation.Statistics.${_n} PROPERTIES
      LABELS "plugin;mpi" TIMEOUT 300 RUN_SERIAL ON
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;LP_NUM_THREADS=0"
      PASS_REGULAR_EXPRESSION "TestStatistics: ok")
  endforeach ()
endif ()
# One .vtu on 2 pvbatch ranks (all cells on rank 0) is redistributed by default.
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  add_test(NAME HybridVolume.Representation.Redistribute.2
    COMMAND ${MPIEXEC_EXECUTABLE} -n 2 --oversubscribe "${PVBATCH_EXECUTABLE}"
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestRedistribute.py" "${_hvr_plugin}"
      "${PROJECT_SOURCE_DIR}/Examples/pvbatch" "${CMAKE_CURRENT_BINARY_DIR}/mpi/meshes/mesh.vtu"
      "${CMAKE_CURRENT_BINARY_DIR}/redistribute")
  set_tests_properties(HybridVolume.Representation.Redistribute.2 PROPERTIES
    LABELS "plugin;mpi" TIMEOUT 300 RUN_SERIAL ON FIXTURES_REQUIRED mpi_meshes
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;LP_NUM_THREADS=0"
    PASS_REGULAR_EXPRESSION "TestRedistribute: ok")
endif ()
# Progress of a long Hybrid Volume render through ParaView's progress handler and the
# representation, and an abort from an AbortCheckEvent observer on the (root's) view window;
# serial and on 2 ranks.
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  foreach (_n 1 2)
    if (_n EQUAL 1)
      set(_launch "${PVBATCH_EXECUTABLE}")
    else ()
      set(_launch "${MPIEXEC_EXECUTABLE}" -n ${_n} --oversubscribe "${PVBATCH_EXECUTABLE}")
    endif ()
    add_test(NAME HybridVolume.Representation.Progress.${_n}
      COMMAND ${_launch} "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestProgress.py"
        "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch" ${_n})
    set_tests_properties(HybridVolume.Representation.Progress.${_n} PROPERTIES
      LABELS "plugin;mpi" TIMEOUT 300 RUN_SERIAL ON
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;LP_NUM_THREADS=0"
      PASS_REGULAR_EXPRESSION "TestProgress: ok" FAIL_REGULAR_EXPRESSION "FAIL ")
  endforeach ()
endif ()
# Interactive renders without LOD: reduced resolution and samples chosen by the frame time,
# full quality on the still render after them, the same reduction on every rank.
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  foreach (_n 1 2)
    if (_n EQUAL 1)
      set(_launch "${PVBATCH_EXECUTABLE}")
    else ()
      set(_launch "${MPIEXEC_EXECUTABLE}" -n ${_n} --oversubscribe "${PVBATCH_EXECUTABLE}")
    endif ()
    add_test(NAME HybridVolume.Representation.Interactive.${_n}
      COMMAND ${_launch} "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestInteractive.py"
        "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch"
        "${CMAKE_CURRENT_BINARY_DIR}/interactive" ${_n})
    set_tests_properties(HybridVolume.Representation.Interactive.${_n} PROPERTIES
      LABELS "plugin;mpi" TIMEOUT 300 RUN_SERIAL ON
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;LP_NUM_THREADS=0"
      PASS_REGULAR_EXPRESSION "TestInteractive: ok" FAIL_REGULAR_EXPRESSION "FAIL ")
  endforeach ()
endif ()
find_program(PVSERVER_EXECUTABLE pvserver)
if (PVSERVER_EXECUTABLE AND MPIEXEC_EXECUTABLE)
  add_test(NAME HybridVolume.ClientServer.2
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run-client-server-test.sh" "${MPIEXEC_EXECUTABLE}"
      "${PVSERVER_EXECUTABLE}" "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestClientServer.py"
      "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch" $<TARGET_FILE:HybridVolumeImageDiff>
      "${PROJECT_SOURCE_DIR}/Data/Baseline/HybridPVBatch-mid-zoom.png" "${CMAKE_CURRENT_BINARY_DIR}/client-server")
  set_tests_properties(HybridVolume.ClientServer.2 PROPERTIES LABELS "plugin;mpi" TIMEOUT 600
    RUN_SERIAL ON PASS_REGULAR_EXPRESSION "client-server: ok")
  # The README's two ways together: PV_PLUGIN_PATH on every pvserver rank, then the example's
  # LoadPlugin(..., remote=True) from the client (2 ranks); and PV_PLUGIN_PATH on a 1-rank
  # server and the client too (as in a GUI started with it), rendering twice in the session.
  foreach (_case "2|server|ServerPluginPath" "1|both|PluginPathBoth")
    string(REPLACE "|" ";" _parts "${_case}")
    list(GET _parts 0 _n)
    list(GET _parts 1 _where)
    list(GET _parts 2 _name)
    add_test(NAME HybridVolume.ClientServer.${_n}.${_name}
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run-client-server-test.sh" "${MPIEXEC_EXECUTABLE}"
        "${PVSERVER_EXECUTABLE}" "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestClientServer.py"
        "${_hvr_plugin}" "${PROJECT_SOURCE_DIR}/Examples/pvbatch" $<TARGET_FILE:HybridVolumeImageDiff>
        "${PROJECT_SOURCE_DIR}/Data/Baseline/HybridPVBatch-mid-zoom.png"
        "${CMAKE_CURRENT_BINARY_DIR}/client-server-${_name}-${_n}" ${_n} ${_where})
    set_tests_properties(HybridVolume.ClientServer.${_n}.${_name} PROPERTIES LABELS "plugin;mpi"
      TIMEOUT 600 RUN_SERIAL ON PASS_REGULAR_EXPRESSION "client-server: ok")
  endforeach ()
endif ()
