# The LuaJIT composition layer (blockdiagram) is plain Lua: nothing to
# build. Its tests run the unit tests and every conformance vector with
# luajit (and with lua5.1 when present: the code keeps to the subset both
# share). They are not C, so they carry the no-sanitize label.
find_program(UBX_LUAJIT luajit REQUIRED)
find_program(UBX_LUA51 lua5.1)

set(UBX_LUA_TESTS test_json test_utils test_compose check_examples)

foreach(t ${UBX_LUA_TESTS})
  add_test(NAME lua_${t} COMMAND ${UBX_LUAJIT} ${CMAKE_CURRENT_SOURCE_DIR}/tests/${t}.lua)
  set_tests_properties(lua_${t} PROPERTIES LABELS "no-sanitize")
endforeach()
add_test(NAME lua_vectors COMMAND ${UBX_LUAJIT} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_vectors.lua)
set_tests_properties(lua_vectors PROPERTIES LABELS "no-sanitize" ENVIRONMENT "LUAJIT=${UBX_LUAJIT}")

if(UBX_LUA51)
  foreach(t ${UBX_LUA_TESTS})
    add_test(NAME lua51_${t} COMMAND ${UBX_LUA51} ${CMAKE_CURRENT_SOURCE_DIR}/tests/${t}.lua)
    set_tests_properties(lua51_${t} PROPERTIES LABELS "no-sanitize")
  endforeach()
  add_test(NAME lua51_vectors COMMAND ${UBX_LUAJIT} ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_vectors.lua)
  set_tests_properties(lua51_vectors PROPERTIES LABELS "no-sanitize" ENVIRONMENT "LUAJIT=${UBX_LUA51}")
endif()
