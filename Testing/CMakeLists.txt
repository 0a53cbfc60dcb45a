add_subdirectory(Core)
add_subdirectory(Cxx)
add_subdirectory(GUI)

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
if (PARAVIEW_EXECUTABLE)
  add_test(NAME HybridVolume.PluginLoad.GUI
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run-gui-test.sh" "$<TARGET_FILE_DIR:HybridVolume>" HybridVolume
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginGUI.py" "${CMAKE_CURRENT_BINARY_DIR}/gui-marker.txt")
  set_tests_properties(HybridVolume.PluginLoad.GUI PROPERTIES LABELS plugin TIMEOUT 400)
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
    "BadPreset|--dataset;enzo;--tf;opaque|unknown preset"
    "BadCamera|--dataset;enzo;--camera;sideways|unknown preset"
    "MissingFile|--input;/nonexistent/mesh.vtu|cannot open input file"
    "BadExtension|--input;${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt|unsupported file type"
    "BadVector|--dataset;enzo;--camera-position;1,2;--focal-point;0,0,0|expected 3")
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
add_test(NAME HybridVolume.CLI.Render
  COMMAND "${CMAKE_COMMAND}" -DCLI=${_hvr_cli} -DOUT=${_hvr_out}
    -DPVPYTHON=${PVPYTHON_EXECUTABLE} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
    -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckCLI.cmake")
set_tests_properties(HybridVolume.CLI.Render PROPERTIES LABELS cli TIMEOUT 600)

# ---- The distributed scheme through MPI (mpiexec -n 1..4; oversubscribed on small machines).
find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
if (MPIEXEC_EXECUTABLE)
  add_test(NAME HybridVolume.MPI.Meshes
    COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/WriteTestMeshes.py"
      "${CMAKE_CURRENT_BINARY_DIR}/mpi/meshes")
  set_tests_properties(HybridVolume.MPI.Meshes PROPERTIES FIXTURES_SETUP mpi_meshes LABELS mpi)
  foreach (_n 1 2 3 4)
    add_test(NAME HybridVolume.MPI.SameImage.${_n}
      COMMAND "${CMAKE_COMMAND}" -DCLI=$<TARGET_FILE:hybrid-render>
        -DDIFF=$<TARGET_FILE:HybridVolumeImageDiff> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DN=${_n}
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi/${_n}
        -DMESH=${CMAKE_CURRENT_BINARY_DIR}/mpi/meshes/mesh.vtu
        -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckMPI.cmake")
    set_tests_properties(HybridVolume.MPI.SameImage.${_n} PROPERTIES LABELS mpi TIMEOUT 900
      RUN_SERIAL ON FIXTURES_REQUIRED mpi_meshes)
  endforeach ()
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
