# The distributed scheme through MPI: `mpiexec -n N hybrid-render` must give the picture of
# one process within a max channel difference of 2/255, for both modes, the three camera
# presets, thresholds auto/0/inf, point and cell data and a random (non-spatial) split.
# The exchanges travel as the statistics say ("exchange"): EXCHANGE_EXPECTED, the path the
# build takes by default (mpi, or pairwise without MPI), unless -DEXCHANGE=mpi|pairwise is
# passed on to every parallel run as --exchange (pairwise: the blocking pair-by-pair path
# that a VTK without MPI takes, here through the MPI controller). One rank exchanges nothing.
# The images are compared by their max channel difference, not vtkRegressionTestImage (see
# Testing/Cxx/HybridVolumeImageDiff.cxx).
# -DCLI=hybrid-render -DDIFF=HybridVolumeImageDiff -DMPIEXEC=mpiexec -DN=ranks -DOUT=dir
#   -DMESH=mesh.vtu (written by WriteTestMeshes.py) -DEXCHANGE_EXPECTED=mpi|pairwise
#   [-DEXCHANGE=mpi|pairwise]
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMPI_MCA_rmaps_base_oversubscribe} 1)
file(MAKE_DIRECTORY "${OUT}")
set(worst 0)
set(exchange_flag)
set(expected "${EXCHANGE_EXPECTED}")
if (DEFINED EXCHANGE AND NOT EXCHANGE STREQUAL "")
  set(exchange_flag --exchange ${EXCHANGE})
  set(expected "${EXCHANGE}")
endif ()
if (N EQUAL 1)
  set(expected none)
endif ()
function(render name ranks)
  if (ranks STREQUAL "serial")
    execute_process(COMMAND "${CLI}" ${ARGN} --output "${OUT}/${name}-serial.png"
      RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  else ()
    execute_process(COMMAND "${MPIEXEC}" -n ${ranks} --oversubscribe "${CLI}" ${ARGN} --threads 1
      ${exchange_flag}
      --output "${OUT}/${name}-${ranks}.png" --stats "${OUT}/${name}-${ranks}.json"
      RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 120)
  endif ()
  if (NOT rc EQUAL 0)
    message(SEND_ERROR "${name} on ${ranks} rank(s): exit ${rc}\n${o}\n${e}")
  endif ()
endfunction()
# compare(name [reference]): name's N-rank picture against the serial one of reference
# (default name). The serial pictures have their own names, so that N = 1 (mpiexec -n 1)
# is compared with a plain process and not with itself.
function(compare name)
  set(ref "${name}")
  if (ARGC GREATER 1)
    set(ref "${ARGV1}")
  endif ()
  execute_process(COMMAND "${DIFF}" "${OUT}/${ref}-serial.png" "${OUT}/${name}-${N}.png" 2
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  message(STATUS "${name}, ${N} ranks vs one process: ${o}${e}")
  if (NOT rc EQUAL 0)
    message(SEND_ERROR "${name}: ${N} ranks differ from one process: ${o}${e}")
  endif ()
endfunction()

set(common --size 80x72 --samples 120 --cells 24000 --dataset enzo)
foreach (cam zoom-out mid-zoom zoom-in)
  render(enzo-${cam} serial ${common} --camera ${cam})
  foreach (variant "hybrid|--mode;hybrid" "oo|--mode;object-order" "t0|--threshold;0" "tinf|--threshold;inf")
    string(REPLACE "|" ";" parts "${variant}")
    list(GET parts 0 tag)
    list(REMOVE_AT parts 0)
    render(enzo-${cam}-${tag} ${N} ${common} --camera ${cam} ${parts})
    compare(enzo-${cam}-${tag} enzo-${cam})
  endforeach ()
endforeach ()
render(enzo-random serial ${common} --camera mid-zoom)
render(enzo-random ${N} ${common} --camera mid-zoom --split random --threshold 0)
compare(enzo-random)
set(file --input "${MESH}" --size 64x64 --samples 100 --camera mid-zoom)
render(point serial ${file} --array temperature)
render(point ${N} ${file} --array temperature --split random)
compare(point)
render(cell serial ${file} --array pressure --cell-data)
render(cell ${N} ${file} --array pressure --cell-data --threshold 0)
compare(cell)
# Empty pieces: one hexahedron (6 tets) over N ranks leaves ranks without cells; a view that
# sees only part of the mesh leaves ranks whose piece is entirely culled.
render(tiny serial --dataset enzo --cells 6 --size 40x40 --samples 50 --tf most-dense)
render(tiny ${N} --dataset enzo --cells 6 --size 40x40 --samples 50 --tf most-dense --split random)
compare(tiny)
render(culled serial ${common} --tf most-dense --camera-position 0.25,0.25,2.5 --focal-point 0.25,0.25,0.5 --view-angle 8)
render(culled ${N} ${common} --tf most-dense --camera-position 0.25,0.25,2.5 --focal-point 0.25,0.25,0.5 --view-angle 8)
compare(culled)

# The statistics of a parallel run.
file(READ "${OUT}/enzo-zoom-in-hybrid-${N}.json" json)
foreach (key mode ranks load_imbalance bytes_sent per_rank)
  string(JSON v ERROR_VARIABLE err GET "${json}" ${key})
  if (err)
    message(SEND_ERROR "stats: missing ${key}")
  endif ()
endforeach ()
# Every parallel run's exchanges took the expected path.
file(GLOB runs "${OUT}/*-${N}.json")
foreach (f IN LISTS runs)
  file(READ "${f}" j)
  string(JSON exchange ERROR_VARIABLE err GET "${j}" exchange)
  if (err)
    message(SEND_ERROR "${f}: no exchange member (${err})")
  elseif (NOT exchange STREQUAL expected)
    message(SEND_ERROR "${f}: exchange '${exchange}', expected '${expected}'")
  endif ()
endforeach ()
string(JSON ranks GET "${json}" ranks)
string(JSON nper LENGTH "${json}" per_rank)
if (NOT ranks EQUAL ${N} OR NOT nper EQUAL ${N})
  message(SEND_ERROR "stats: ranks ${ranks}, per_rank entries ${nper}, expected ${N}")
endif ()
