# The LuaJIT composition layer (blockdiagram) is plain Lua: nothing to
# build. Its tests run the unit tests and every conformance vector with
# luajit, and with lua5.1 when present (the code keeps to the subset both
# share). They are not C, so they carry the no-sanitize label.
find_program(UBX_LUAJIT luajit REQUIRED)
find_program(UBX_LUA51 lua5.1)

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
