# End-to-end checks of hybrid-render: renders, PNG and JSON outputs with the documented keys,
# every input kind (.vtu, .pvtu, .vtk; point and cell arrays), colour-map presets, cameras.
# Run with cmake -DCLI=path/to/hybrid-render -DOUT=dir -DPVPYTHON=pvpython -DSRC=... -P CheckCLI.cmake
set(_fail 0)
function(run name)
  execute_process(COMMAND "${CLI}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if (NOT rc EQUAL 0)
    message(SEND_ERROR "${name}: exit ${rc}\n${out}\n${err}")
  else ()
    message(STATUS "${name}: ok")
  endif ()
  set(_last_out "${out}" PARENT_SCOPE)
  set(_last_err "${err}" PARENT_SCOPE)
  set(_last_rc "${rc}" PARENT_SCOPE)
endfunction()

function(expect_keys file)
  file(READ "${file}" json)
  foreach (key total_seconds phases cells samples partials peak_sample_bytes image
      samples_per_ray threads ${ARGN})
    string(JSON v ERROR_VARIABLE e GET "${json}" ${key})
    if (e)
      message(SEND_ERROR "${file}: missing key ${key}")
    endif ()
  endforeach ()
  foreach (key total culled_frustum culled_opacity sampled)
    string(JSON v ERROR_VARIABLE e GET "${json}" cells ${key})
    if (e)
      message(SEND_ERROR "${file}: missing key cells.${key}")
    endif ()
  endforeach ()
  string(JSON w GET "${json}" image 0)
  string(JSON s GET "${json}" samples)
  if (w LESS 1 OR s LESS 1)
    message(SEND_ERROR "${file}: empty frame (image width ${w}, samples ${s})")
  endif ()
endfunction()

run(enzo --dataset enzo --cells 20000 --size 96x80 --samples 200 --threads 2
  --output "${OUT}/enzo.png" --stats "${OUT}/enzo.json")
if (NOT EXISTS "${OUT}/enzo.png")
  message(SEND_ERROR "no PNG written")
endif ()
# hybrid-render's own members, added to the mapper's JSON.
set(_app_keys load_seconds distribute_seconds render_window_seconds mapper dataset input_cells
  transfer_function camera unit_distance)
expect_keys("${OUT}/enzo.json" ${_app_keys})
file(READ "${OUT}/enzo.json" j)
string(JSON ww GET "${j}" image 0)
string(JSON hh GET "${j}" image 1)
string(JSON spr GET "${j}" samples_per_ray)
string(JSON th GET "${j}" threads)
if (NOT ww EQUAL 96 OR NOT hh EQUAL 80 OR NOT spr EQUAL 200 OR NOT th EQUAL 2)
  message(SEND_ERROR "stats do not reflect the flags: image ${ww}x${hh}, S ${spr}, threads ${th}")
endif ()
# The printed table names every phase of the JSON (whatever the mapper calls its phases).
string(JSON nphases ERROR_VARIABLE e LENGTH "${j}" phases)
if (e OR nphases LESS 1)
  message(SEND_ERROR "enzo.json: no phases (${e})")
else ()
  math(EXPR last "${nphases} - 1")
  foreach (i RANGE ${last})
    string(JSON phase MEMBER "${j}" phases ${i})
    if (NOT _last_out MATCHES "${phase}")
      message(SEND_ERROR "phase '${phase}' of the JSON is not in the printed table:\n${_last_out}")
    endif ()
  endforeach ()
endif ()
if (NOT _last_out MATCHES "load \\(apart from the frame\\)")
  message(SEND_ERROR "the load time was not printed:\n${_last_out}")
endif ()

foreach (cam zoom-out mid-zoom zoom-in)
  foreach (tf most-dense most-light)
    run("${cam}-${tf}" --dataset enzo --cells 6000 --size 40x40 --samples 64 --camera ${cam} --tf ${tf}
      --stats "${OUT}/${cam}-${tf}.json")
  endforeach ()
endforeach ()
# VTK's mappers have no statistics of their own: the JSON still holds the app's members.
run(bunyk-stats --dataset enzo --cells 3000 --size 32x32 --mapper bunyk --stats "${OUT}/bunyk.json")
file(READ "${OUT}/bunyk.json" j)
foreach (key total_seconds image ${_app_keys})
  string(JSON v ERROR_VARIABLE e GET "${j}" ${key})
  if (e)
    message(SEND_ERROR "bunyk.json: missing key ${key}")
  endif ()
endforeach ()
string(JSON m GET "${j}" mapper)
string(JSON n GET "${j}" input_cells)
if (NOT m STREQUAL "bunyk" OR n LESS 1)
  message(SEND_ERROR "bunyk.json: mapper '${m}', input_cells ${n}")
endif ()
run(custom-ortho --dataset enzo --cells 6000 --size 40x30 --samples 64 --camera-position 0.5,0.5,3
  --focal-point 0.5,0.5,0.5 --view-up 0,1,0 --parallel-scale 0.7 --background 0.2,0.2,0.2
  --unit-distance 0.05 --output "${OUT}/ortho.png")

# Files written by pvpython.
execute_process(COMMAND "${PVPYTHON}" "${SRC}/Python/WriteTestMeshes.py" "${OUT}/meshes"
  RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if (NOT rc EQUAL 0)
  message(SEND_ERROR "WriteTestMeshes failed: ${o} ${e}")
endif ()
foreach (ext vtu pvtu vtk)
  run("input-${ext}" --input "${OUT}/meshes/mesh.${ext}" --array temperature --size 40x40
    --samples 64 --stats "${OUT}/input-${ext}.json")
  expect_keys("${OUT}/input-${ext}.json" ${_app_keys})
endforeach ()
run(cell-data --input "${OUT}/meshes/mesh.vtu" --array pressure --cell-data --size 40x40
  --samples 64 --stats "${OUT}/cell.json")
expect_keys("${OUT}/cell.json" ${_app_keys})
run(colormap --input "${OUT}/meshes/mesh.vtu" --array temperature --colormap
  "${OUT}/meshes/preset.json" --size 40x40 --samples 64)

# Errors on real files: a clear message and a non-zero exit.
foreach (case "broken.json|--array;temperature;--colormap;${OUT}/meshes/broken.json|not valid JSON"
    "no-array|--array;nothere|no point array named"
    "cell-array-as-point|--array;pressure|no point array named")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts -1 regex)
  list(REMOVE_AT parts 0 -1)
  execute_process(COMMAND "${CLI}" --input "${OUT}/meshes/mesh.vtu" --size 20x20 ${parts}
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  if (rc EQUAL 0 OR NOT e MATCHES "${regex}")
    message(SEND_ERROR "${name}: expected a failure with '${regex}', got exit ${rc}: ${e}")
  else ()
    message(STATUS "${name}: fails as expected")
  endif ()
endforeach ()
