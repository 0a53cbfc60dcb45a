# The exact integral's coefficient tables (Rendering/Core/HvrExactIntegralTables.inc) are
# exactly what scripts/gen_exact_integral_tables.py prints: the generator derives them from
# first principles (exact rationals, 50-digit mpmath) and checks them as it prints, so a table
# edited by hand, or a generator changed without regenerating, fails here.
# cmake -DPYTHON=python3 -DGENERATOR=... -DFILE=... -DOUT=... -P CheckGeneratedTables.cmake
execute_process(COMMAND "${PYTHON}" "${GENERATOR}" OUTPUT_FILE "${OUT}" RESULT_VARIABLE rc
  ERROR_VARIABLE err)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "${GENERATOR} failed (${rc}; it needs Debian's python3-mpmath):\n${err}")
endif ()
execute_process(COMMAND "${CMAKE_COMMAND}" -E compare_files "${OUT}" "${FILE}" RESULT_VARIABLE same)
if (NOT same EQUAL 0)
  message(FATAL_ERROR "${FILE} is not the generator's output (${OUT}): regenerate it with\n"
    "  python3 scripts/gen_exact_integral_tables.py > Rendering/Core/HvrExactIntegralTables.inc")
endif ()
message(STATUS "${FILE}: the generator's output")
