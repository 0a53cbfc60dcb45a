# The "Hybrid Volume" representation in pvbatch (Examples/pvbatch/render_hybrid_volume.py):
# with N=1 it renders every scene in one process and compares two of them with baselines
# (max channel difference 2/255: same code and machine, the only slack is rounding in the
# blend); with N>1 (`mpiexec -n N pvbatch`, IceT compositing the ranks' tiles) every scene
# must give the serial picture within 3/255 (the issue's bound; measured 1/255) and the
# baselines within 3/255. Scenes: a mid-zoom view, a zoom-in in object-order mode, pure
# image order (threshold 0), a clip that leaves some ranks without cells, and the mesh as a
# block of a multiblock dataset.
# The pictures are compared by their max channel difference (HybridVolumeImageDiff), not
# vtkRegressionTestImage, whose error cannot bound every channel (see HybridVolumeImageDiff.cxx).
# -DPVBATCH -DMPIEXEC -DEXAMPLE -DPLUGIN -DDIFF -DOUT -DBASELINES -DN
set(ENV{OMPI_ALLOW_RUN_AS_ROOT} 1)
set(ENV{OMPI_ALLOW_RUN_AS_ROOT_CONFIRM} 1)
set(ENV{OMPI_MCA_rmaps_base_oversubscribe} 1)
set(ENV{LP_NUM_THREADS} 0)
file(MAKE_DIRECTORY "${OUT}")
set(common --plugin "${PLUGIN}" --cells 60000 --size 240 200 --samples 256 --threads 1)
set(scenes
  "mid-zoom,--camera,mid-zoom"
  "zoom-in-oo,--camera,zoom-in,--mode,object-order,--tf,dense"
  "image-order,--camera,zoom-out,--threshold,0"
  "clipped,--camera,mid-zoom,--clip-x,0.3,--tf,most-dense"
  "multiblock,--camera,mid-zoom,--group")
set(baselined mid-zoom zoom-in-oo)

function(diff a b tol what)
  execute_process(COMMAND "${DIFF}" "${a}" "${b}" ${tol}
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  string(STRIP "${o}${e}" msg)
  message(STATUS "${what}: ${msg}")
  if (NOT rc EQUAL 0)
    message(SEND_ERROR "${what}: above ${tol}/255: ${msg}")
  endif ()
endfunction()

foreach (scene IN LISTS scenes)
  string(REPLACE "," ";" parts "${scene}")
  list(GET parts 0 name)
  list(REMOVE_AT parts 0)
  set(png "${OUT}/${name}-${N}.png")
  set(json "${OUT}/${name}-${N}.json")
  file(REMOVE "${png}" "${json}")
  if (N EQUAL 1)
    set(launch "${PVBATCH}")
  else ()
    set(launch "${MPIEXEC}" -n ${N} --oversubscribe "${PVBATCH}")
  endif ()
  execute_process(COMMAND ${launch} "${EXAMPLE}" ${common} ${parts} --screenshot "${png}" --stats "${json}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 240)
  if (NOT rc EQUAL 0 OR NOT EXISTS "${png}")
    message(SEND_ERROR "${name} on ${N} rank(s): exit ${rc}\n${o}\n${e}")
    continue ()
  endif ()
  # The renderer's statistics come from rank 0 and cover every rank.
  file(READ "${json}" stats)
  string(JSON ranks ERROR_VARIABLE err GET "${stats}" hybrid ranks)
  if (err OR NOT ranks EQUAL N)
    message(SEND_ERROR "${name}: statistics report ${ranks} ranks, expected ${N} (${err})")
  endif ()
  string(JSON li ERROR_VARIABLE err GET "${stats}" hybrid load_imbalance)
  if (err OR li LESS 1)
    message(SEND_ERROR "${name}: load imbalance ${li} (${err})")
  endif ()
  if (N EQUAL 1)
    list(FIND baselined ${name} b)
    if (NOT b EQUAL -1)
      diff("${BASELINES}/HybridPVBatch-${name}.png" "${png}" 2 "${name}, serial vs baseline")
    endif ()
  else ()
    diff("${OUT}/${name}-1.png" "${png}" 3 "${name}, ${N} ranks vs serial")
    list(FIND baselined ${name} b)
    if (NOT b EQUAL -1)
      diff("${BASELINES}/HybridPVBatch-${name}.png" "${png}" 3 "${name}, ${N} ranks vs baseline")
    endif ()
  endif ()
endforeach ()

# Logging on request: rank 0 prints the frame table and the per-rank table every render.
if (NOT N EQUAL 1)
  execute_process(COMMAND ${launch} "${EXAMPLE}" --plugin "${PLUGIN}" --cells 6000 --size 64 64
      --samples 64 --log-statistics
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 240)
  math(EXPR last "${N} - 1")
  if (NOT rc EQUAL 0 OR NOT "${o}${e}" MATCHES "load imbalance \\(slowest busy / average busy\\)"
      OR NOT "${o}${e}" MATCHES "rank ${last}" OR NOT "${o}${e}" MATCHES "sample_small_cells")
    message(SEND_ERROR "--log-statistics on ${N} ranks: no per-rank statistics table (exit ${rc})\n${o}\n${e}")
  endif ()
endif ()
