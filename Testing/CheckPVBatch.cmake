# The "Hybrid Volume" representation in pvbatch (Examples/pvbatch/render_hybrid_volume.py):
# with N=1 it renders every scene in one process and compares two of them with baselines
# (max channel difference 2/255: same code and machine, the only slack is rounding in the
# blend); with N>1 (`mpiexec -n N pvbatch`, IceT compositing the ranks' tiles) every scene
# must give the serial picture within 3/255 (the issue's bound; measured 1/255) and the
# baselines within 3/255. Scenes: a mid-zoom view, a zoom-in in object-order mode, the same
# zoom-in in hybrid mode (N>1 only: on one process it is the object-order scene), pure
# image order (threshold 0), a clip that leaves some ranks without cells, and the mesh as a
# block of a multiblock dataset.
# The zoom-in's balance (N>1), from the per-rank counts of the statistics, which do not
# depend on timing: each rank generates its own block of the mesh, and the zoom-in looks into
# one or two of them, so object order leaves the samples there (slowest rank / average:
# measured 2.00 at N=2, 2.60 at N=4), while hybrid (automatic threshold) must classify cells
# large, send them to other ranks, sample them there, and bring the samples' imbalance to at
# most 1.4 and at least 0.5 below object order's (measured 1.05 and 1.07). The timed
# load_imbalance is only checked to be 1 on one process and at least 1 on several.
# The pictures are compared by their max channel difference (HybridVolumeImageDiff), not
# vtkRegressionTestImage, whose error cannot bound every channel (see HybridVolumeImageDiff.cxx).
# Every scene must draw something, on every rank count: the share of its pixels that differ from
# the grey background (by more than 4/255) must lie within the scene's bounds below, and its
# statistics must count samples and sampled cells; the comparisons' blank-image guard is told the
# background too, so that two pictures of nothing agree with nothing. The multiblock scene
# renders the mesh of the mid-zoom scene as a block: it must give the mid-zoom picture (within
# 2/255, the serial bound; measured 0). The clip must have removed cells.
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
  "zoom-in-hybrid,--camera,zoom-in,--tf,dense"
  "image-order,--camera,zoom-out,--threshold,0"
  "clipped,--camera,mid-zoom,--clip-x,0.3,--tf,most-dense"
  "multiblock,--camera,mid-zoom,--group")
set(baselined mid-zoom zoom-in-oo)
set(background 0.32,0.34,0.43) # the example's view background
# Lit fraction bounds of each scene: measured on 1, 2 and 4 ranks here (mid-zoom and multiblock
# 0.550, zoom-in 1.000, image-order (zoom-out) 0.155, clipped 0.531), +-20% (at least
# 0.03): room for other Mesa or compilers at the faint edges, while a scene that draws nothing,
# loses a rank's piece or draws the background over the volume fails.
set(lit_mid-zoom 0.44 0.66)
set(lit_zoom-in-oo 0.97 1.0)
set(lit_zoom-in-hybrid 0.97 1.0) # the same picture as zoom-in-oo (compared below)
set(lit_image-order 0.12 0.19)
set(lit_clipped 0.42 0.64)
set(lit_multiblock 0.44 0.66)

# Slowest rank's samples over the average, times 1000 (CMake's math is integer), into var.
function(samples_imbalance stats var)
  string(JSON n LENGTH "${stats}" hybrid per_rank)
  set(sum 0)
  set(worst 0)
  math(EXPR last "${n} - 1")
  foreach (r RANGE ${last})
    string(JSON s GET "${stats}" hybrid per_rank ${r} samples)
    math(EXPR sum "${sum} + ${s}")
    if (s GREATER worst)
      set(worst ${s})
    endif ()
  endforeach ()
  if (sum EQUAL 0)
    set(${var} 1000 PARENT_SCOPE)
  else ()
    math(EXPR milli "${worst} * ${n} * 1000 / ${sum}")
    set(${var} ${milli} PARENT_SCOPE)
  endif ()
endfunction()

# Sum over the ranks of a per_rank member (a path of keys) into var.
function(rank_sum stats var)
  string(JSON n LENGTH "${stats}" hybrid per_rank)
  set(sum 0)
  math(EXPR last "${n} - 1")
  foreach (r RANGE ${last})
    string(JSON v GET "${stats}" hybrid per_rank ${r} ${ARGN})
    math(EXPR sum "${sum} + ${v}")
  endforeach ()
  set(${var} ${sum} PARENT_SCOPE)
endfunction()

function(diff a b tol what)
  execute_process(COMMAND "${DIFF}" "${a}" "${b}" ${tol} --background ${background}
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
  if (name STREQUAL "zoom-in-hybrid" AND N EQUAL 1)
    continue ()
  endif ()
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
  if (err OR li LESS 1 OR (N EQUAL 1 AND NOT li EQUAL 1))
    message(SEND_ERROR "${name}: load imbalance ${li} on ${N} rank(s) (${err})")
  endif ()
  if (name STREQUAL "zoom-in-oo" AND NOT N EQUAL 1)
    rank_sum("${stats}" large cells large)
    samples_imbalance("${stats}" oo_imbalance)
    message(STATUS "${name}: samples imbalance ${oo_imbalance}/1000, ${large} large cells")
    if (NOT large EQUAL 0)
      message(SEND_ERROR "${name}: object order classified ${large} cells large")
    endif ()
  elseif (name STREQUAL "zoom-in-hybrid")
    rank_sum("${stats}" large cells large)
    rank_sum("${stats}" received large_cells_received)
    rank_sum("${stats}" large_samples large_cell_samples)
    samples_imbalance("${stats}" hy_imbalance)
    message(STATUS "${name}: samples imbalance ${hy_imbalance}/1000 (object order "
      "${oo_imbalance}/1000), ${large} large cells, ${received} received by other ranks, "
      "${large_samples} samples taken of received large cells")
    if (NOT large GREATER 0 OR NOT received GREATER 0 OR NOT large_samples GREATER 0)
      message(SEND_ERROR "${name}: no large cells moved (${large} large, ${received} received, "
        "${large_samples} samples of them)")
    endif ()
    math(EXPR bound "${oo_imbalance} - 500")
    if (NOT DEFINED oo_imbalance OR hy_imbalance GREATER 1400 OR hy_imbalance GREATER bound)
      message(SEND_ERROR "${name}: samples imbalance ${hy_imbalance}/1000, expected at most "
        "1400 and at most object order's (${oo_imbalance}) - 500")
    endif ()
  endif ()
  # Something was sampled, and the picture shows it over the background.
  string(JSON samples ERROR_VARIABLE err GET "${stats}" hybrid samples)
  string(JSON sampled ERROR_VARIABLE err2 GET "${stats}" hybrid cells sampled)
  if (err OR err2 OR NOT samples GREATER 0 OR NOT sampled GREATER 0)
    message(SEND_ERROR "${name} on ${N} rank(s): ${samples} samples of ${sampled} cells (${err}${err2})")
  endif ()
  string(JSON tets_${name} ERROR_VARIABLE err GET "${stats}" hybrid cells total)
  execute_process(COMMAND "${DIFF}" --lit "${png}" ${background} ${lit_${name}}
    RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
  string(STRIP "${o}${e}" msg)
  message(STATUS "${name}, ${N} rank(s): ${msg}")
  if (NOT rc EQUAL 0)
    message(SEND_ERROR "${name} on ${N} rank(s): the picture's lit fraction is out of bounds: ${msg}")
  endif ()
  if (N EQUAL 1)
    list(FIND baselined ${name} b)
    if (NOT b EQUAL -1)
      diff("${BASELINES}/HybridPVBatch-${name}.png" "${png}" 2 "${name}, serial vs baseline")
    endif ()
  else ()
    # The hybrid zoom-in's serial picture is the object-order one (one process: no mode).
    set(serial ${name})
    if (name STREQUAL "zoom-in-hybrid")
      set(serial zoom-in-oo)
    endif ()
    diff("${OUT}/${serial}-1.png" "${png}" 3 "${name}, ${N} ranks vs serial")
    list(FIND baselined ${serial} b)
    if (NOT b EQUAL -1)
      diff("${BASELINES}/HybridPVBatch-${serial}.png" "${png}" 3 "${name}, ${N} ranks vs baseline")
    endif ()
  endif ()
endforeach ()
# The multiblock scene is the mid-zoom one, its mesh as a block; the clip removed cells.
if (EXISTS "${OUT}/multiblock-${N}.png" AND EXISTS "${OUT}/mid-zoom-${N}.png")
  diff("${OUT}/mid-zoom-${N}.png" "${OUT}/multiblock-${N}.png" 2
    "multiblock vs mid-zoom, ${N} rank(s)")
endif ()
if (NOT tets_clipped LESS tets_mid-zoom)
  message(SEND_ERROR "clipped: ${tets_clipped} tetrahedra rendered, the whole mesh ${tets_mid-zoom}")
endif ()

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
