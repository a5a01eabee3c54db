# Helpers every part of the runtime uses, so that modules and tests are built
# the same way everywhere.
#
#   ubx_add_module(NAME SOURCES a.c b.c [LIBS x y])
#       builds NAME.so into ${UBX_MODULE_DIR} (the import name is NAME:
#       `imports = { "NAME" }`), linked against libubx.
#   ubx_add_c_test(NAME SOURCES t.c [LIBS x] [LABELS l] [ENV K=V ...] [ISOLATED])
#       builds a test program and registers it with CTest; UBX_MODULES points
#       at the build tree's module directory. ISOLATED: the test uses
#       message queues or shared memory and runs through UBX_ISOLATED.
#   UBX_ISOLATED
#       the command prefix of every test that needs /dev/mqueue or /dev/shm
#       (add_test(NAME n COMMAND ${UBX_ISOLATED} prog args)): its own
#       namespaces with both mounted fresh (runtime/tests/isolated.sh), so
#       that it needs nothing an earlier test or the machine set up.

set(UBX_ISOLATED bash "${CMAKE_CURRENT_LIST_DIR}/../tests/isolated.sh")

function(ubx_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} MODULE ${M_SOURCES})
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${UBX_MODULE_DIR}"
    C_VISIBILITY_PRESET hidden)
  target_link_libraries(${name} PRIVATE ubx ${M_LIBS})
  install(TARGETS ${name} LIBRARY DESTINATION lib/ubx/modules)
endfunction()

function(ubx_add_c_test name)
  cmake_parse_arguments(T "ISOLATED" "" "SOURCES;LIBS;LABELS;ENV" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  target_link_libraries(${name} PRIVATE ubx ${T_LIBS})
  if(T_ISOLATED)
    add_test(NAME ${name} COMMAND ${UBX_ISOLATED} $<TARGET_FILE:${name}>)
  else()
    add_test(NAME ${name} COMMAND ${name})
  endif()
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "UBX_MODULES=${UBX_MODULE_DIR};${T_ENV}"
    TIMEOUT 120)
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
