# ubx_add_fuzzer(NAME SOURCES ... [LIBS ...] [DEFINES ...] CORPUS DIR): a
# libFuzzer harness (clang, in the sanitizer build: -fsanitize=fuzzer on top
# of ASan+UBSan) and its CTest `fuzz_NAME`, which runs it for
# $UBX_FUZZ_SECONDS (default 20) from the seed corpus DIR (in the
# repository, next to the harness: seeds and every crash found so far as a
# regression input). Elsewhere (gcc, no sanitizers) nothing is added.
# `make fuzz` runs every one for FUZZ_SECONDS (tests/fuzz_run.sh).
function(ubx_add_fuzzer name)
  cmake_parse_arguments(F "" "CORPUS" "SOURCES;LIBS;DEFINES" ${ARGN})
  if(NOT UBX_SANITIZE OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    return()
  endif()
  add_executable(fuzz_${name} ${F_SOURCES})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  if(F_DEFINES)
    target_compile_definitions(fuzz_${name} PRIVATE ${F_DEFINES})
  endif()
  # isolated (tests/isolated.sh): a harness with a node has a log ring in
  # /dev/shm, which a crash would leave behind
  add_test(NAME fuzz_${name}
    COMMAND ${UBX_ISOLATED} bash "${PROJECT_SOURCE_DIR}/tests/fuzz_run.sh" $<TARGET_FILE:fuzz_${name}> "${F_CORPUS}")
  # the script bounds the run itself (UBX_FUZZ_SECONDS); the time-out is
  # a guard for make fuzz's long runs
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 864000)
endfunction()
