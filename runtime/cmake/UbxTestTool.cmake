# Tools that only some tests need (lua5.1, node, qemu). A test is never left
# out silently: configured by the Makefile (UBX_REQUIRE_ALL_TESTS=ON, after
# make setup installed everything) a missing tool stops the configure with
# its reason; configured by hand (say on a robot PC without node or qemu)
# the tests that need it are left out with a warning and listed in
# <build>/tests-left-out.txt, which `make test`'s summary reports (and
# under CI=true counts as a failure).
option(UBX_REQUIRE_ALL_TESTS "Fail the configure when a tool some tests need is missing" OFF)
set_property(GLOBAL PROPERTY UBX_TESTS_LEFT_OUT "")

# Sets VAR to the path of PROGRAM; WHAT names the tests that need it. A
# program not found before is looked for again at every configure (CMake
# repeats a search whose cached result is NOTFOUND).
function(ubx_test_tool var program what)
  find_program(${var} ${program})
  if(NOT ${var})
    if(UBX_REQUIRE_ALL_TESTS)
      message(FATAL_ERROR "${program} not found: the tests ${what} need it (make setup installs it)")
    endif()
    message(WARNING "${program} not found: the tests ${what} are left out")
    set_property(GLOBAL APPEND PROPERTY UBX_TESTS_LEFT_OUT "${what}: ${program} not found")
  endif()
endfunction()

# Writes <build>/tests-left-out.txt: one line per group of tests left out
# (an empty file when every test is registered).
function(ubx_write_tests_left_out)
  get_property(left GLOBAL PROPERTY UBX_TESTS_LEFT_OUT)
  set(text "")
  foreach(line IN LISTS left)
    string(APPEND text "${line}\n")
  endforeach()
  file(WRITE "${CMAKE_BINARY_DIR}/tests-left-out.txt" "${text}")
endfunction()
