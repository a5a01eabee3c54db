# The LuaJIT composition layer (blockdiagram) is plain Lua: nothing to
# build. Its tests run the unit tests and every conformance vector with
# luajit, and with lua5.1 when present (the code keeps to the subset both
# share). They are not C, so they carry the no-sanitize label.
find_program(UBX_LUAJIT luajit REQUIRED)
ubx_test_tool(UBX_LUA51 lua5.1 "lua51_*")

set(UBX_LUA_TESTS test_json test_utils test_compose check_examples test_robustness)
set(UBX_LUA_VMS "lua=${UBX_LUAJIT}")
if(UBX_LUA51)
  list(APPEND UBX_LUA_VMS "lua51=${UBX_LUA51}")
endif()

foreach(vm ${UBX_LUA_VMS})
  string(REPLACE "=" ";" vm_parts "${vm}")
  list(GET vm_parts 0 prefix)
  list(GET vm_parts 1 interpreter)
  foreach(t ${UBX_LUA_TESTS})
    add_test(NAME ${prefix}_${t} COMMAND ${interpreter} ${CMAKE_CURRENT_SOURCE_DIR}/tests/${t}.lua)
    set_tests_properties(${prefix}_${t} PROPERTIES LABELS "no-sanitize")
  endforeach()
  # usc-flatten.lua runs under the interpreter being tested
  add_test(NAME ${prefix}_vectors COMMAND ${UBX_LUAJIT} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_vectors.lua)
  set_tests_properties(${prefix}_vectors PROPERTIES LABELS "no-sanitize" ENVIRONMENT "LUAJIT=${interpreter}")
endforeach()

# The composition examples in the real runtime: registered at the end of the
# top-level directory, once ubx-launch, ubx-mq and the blocks exist.
function(ubx_lua_register_run_examples)
  if(TARGET ubx-launch AND TARGET ubx-mq AND NOT UBX_BLOCKS)
    add_test(NAME lua_composition_examples_run
      COMMAND ${UBX_ISOLATED} bash "${UBX_LUA_DIR}/tests/run_examples.sh")
    set_tests_properties(lua_composition_examples_run PROPERTIES
      ENVIRONMENT "UBX_LAUNCH=$<TARGET_FILE:ubx-launch>;UBX_MQ=$<TARGET_FILE:ubx-mq>;UBX_MODULES=${UBX_MODULE_DIR}"
      LABELS mqueue TIMEOUT 120)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL ubx_lua_register_run_examples)

# The JSON reader under libFuzzer, through LuaJIT (sanitizer build only).
ubx_add_fuzzer(json_read SOURCES tests/fuzz_json_read.c LIBS PkgConfig::LUAJIT
  DEFINES UBX_FUZZ_LUA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/json_read")
