# Runs hybrid-render once and checks the outcome: with EXPECT=fail a non-zero exit (not a
# crash or a timeout) and stderr matching MATCH; with EXPECT=ok exit 0 and stdout matching
# MATCH. Nothing it prints may match NOT_MATCH.
# cmake -DCLI=hybrid-render -DARGS="arg1|arg2|..." -DEXPECT=ok|fail [-DMATCH=regex]
#       [-DNOT_MATCH=regex] -P CheckCLIRun.cmake
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND "${CLI}" ${args} RESULT_VARIABLE rc OUTPUT_VARIABLE out
  ERROR_VARIABLE err TIMEOUT 300)
set(what "hybrid-render ${args}\nexit: ${rc}\nstdout:\n${out}\nstderr:\n${err}")
if (EXPECT STREQUAL "fail")
  if (NOT rc MATCHES "^[0-9]+$" OR rc EQUAL 0 OR rc GREATER 127)
    message(FATAL_ERROR "expected a clean failure (non-zero exit, no crash):\n${what}")
  endif ()
  set(checked "${err}")
elseif (EXPECT STREQUAL "ok")
  if (NOT rc EQUAL 0)
    message(FATAL_ERROR "expected success:\n${what}")
  endif ()
  set(checked "${out}")
else ()
  message(FATAL_ERROR "EXPECT must be ok or fail, not '${EXPECT}'")
endif ()
if (DEFINED MATCH AND NOT MATCH STREQUAL "" AND NOT checked MATCHES "${MATCH}")
  message(FATAL_ERROR "expected the output to match '${MATCH}':\n${what}")
endif ()
if (DEFINED NOT_MATCH AND NOT NOT_MATCH STREQUAL "" AND "${out}${err}" MATCHES "${NOT_MATCH}")
  message(FATAL_ERROR "the output must not match '${NOT_MATCH}':\n${what}")
endif ()
message(STATUS "ok: ${EXPECT}")
