# Helpers every part of the runtime uses, so that modules and tests are built
# the same way everywhere. Installed with the runtime (lib/cmake/ubx), they
# build blocks out of tree too: find_package(ubx) includes this file with
# UBX_LIBRARY set to the imported ubx::ubx.
#
#   ubx_add_module(NAME SOURCES a.c b.cpp [LIBS x y] [DEFINES K=V ...])
#       builds NAME.so into ${UBX_MODULE_DIR} (the import name is NAME:
#       `imports = { "NAME" }`), linked against libubx; installs it to
#       PREFIX/lib/ubx/modules, where it finds the libubx beside it.
#       Sources may be C or C++ (a C++ module needs the CXX language
#       enabled). DEFINES builds one source several times as different
#       modules (ramp_int8, ramp_double, ... from ramp.c).
#   ubx_add_c_test(NAME SOURCES t.c [LIBS x] [LABELS l] [ENV K=V ...] [ISOLATED])
#       builds a test program and registers it with CTest; UBX_MODULES points
#       at the build tree's module directory. ISOLATED: the test uses
#       message queues or shared memory and runs through UBX_ISOLATED.
#   UBX_ISOLATED
#       the command prefix of every test that needs /dev/mqueue or /dev/shm
#       (add_test(NAME n COMMAND ${UBX_ISOLATED} prog args)): its own
#       namespaces with both mounted fresh (runtime/tests/isolated.sh), so
#       that it needs nothing an earlier test or the machine set up.

if(EXISTS "${CMAKE_CURRENT_LIST_DIR}/../tests/isolated.sh")
  set(UBX_ISOLATED bash "${CMAKE_CURRENT_LIST_DIR}/../tests/isolated.sh")
endif()
# The library modules link: the target in this tree, ubx::ubx out of it.
if(NOT UBX_LIBRARY)
  set(UBX_LIBRARY ubx)
endif()
# Out of tree, modules go to BUILD/modules (UBX_MODULES=BUILD/modules).
if(NOT UBX_MODULE_DIR)
  set(UBX_MODULE_DIR "${CMAKE_BINARY_DIR}/modules")
endif()

function(ubx_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;LIBS;DEFINES" ${ARGN})
  add_library(${name} MODULE ${M_SOURCES})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${UBX_MODULE_DIR}"
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    INSTALL_RPATH "$ORIGIN/../..")
  if(M_DEFINES)
    target_compile_definitions(${name} PRIVATE ${M_DEFINES})
  endif()
  target_link_libraries(${name} PRIVATE ${UBX_LIBRARY} ${M_LIBS})
  install(TARGETS ${name} LIBRARY DESTINATION lib/ubx/modules)
endfunction()

# The C tests' time limit: a coverage build (coverage/run.sh: atomic
# counters on every line) runs the threaded tests several times slower.
set(UBX_C_TEST_TIMEOUT 120 CACHE STRING "Seconds each C unit test may take")

function(ubx_add_c_test name)
  cmake_parse_arguments(T "ISOLATED" "" "SOURCES;LIBS;LABELS;ENV" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  target_link_libraries(${name} PRIVATE ${UBX_LIBRARY} ${T_LIBS})
  if(T_ISOLATED)
    add_test(NAME ${name} COMMAND ${UBX_ISOLATED} $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "UBX_MODULES=${UBX_MODULE_DIR};${T_ENV}"
    TIMEOUT ${UBX_C_TEST_TIMEOUT})
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
