# libubx, the runtime core: one .c per concept. Unit tests (test_*.c) sit
# beside the code; testmod/ holds modules built only for them.
set(UBX_CORE_SOURCES
  array.c error.c node.c module.c registry.c type.c proto.c block.c config.c
  dynamics.c port.c time.c log.c catalog.c name_index.c module_dir.c constraint.c number.c)

add_library(ubx SHARED ${UBX_CORE_SOURCES})
target_include_directories(ubx PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/../include>" "$<INSTALL_INTERFACE:include>")
target_link_libraries(ubx PUBLIC Threads::Threads dl rt)
set_target_properties(ubx PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
  LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/libubx.map")
target_link_options(ubx PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/libubx.map")
# The core's calls to its own public functions (ubx_port_write from the
# typed wrappers, ubx_cblock_step from the launcher's paths) bind inside
# the library: direct calls, not through the PLT (nothing interposes them).
target_compile_options(ubx PRIVATE -fno-semantic-interposition)
target_link_options(ubx PRIVATE "-Wl,-Bsymbolic-functions")
# libubx.so.0 for the runtime, the libubx.so link and the headers for
# building against it (the dev package; the CMake package exports ubx::ubx).
install(TARGETS ubx EXPORT ubxTargets LIBRARY DESTINATION lib COMPONENT runtime NAMELINK_COMPONENT dev)
install(DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/../include/ubx" DESTINATION include COMPONENT dev)

# The LuaJIT FFI declarations: ubx.h through the preprocessor with UBX_FFI
# (no system headers, no macros left), for the Lua layer's ffi.cdef.
set(UBX_HEADER "${CMAKE_CURRENT_SOURCE_DIR}/../include/ubx/ubx.h")
set(UBX_CDEF "${UBX_OUTPUT_DIR}/lib/ubx/ubx_cdef.h")
add_custom_command(OUTPUT "${UBX_CDEF}"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${UBX_OUTPUT_DIR}/lib/ubx"
  COMMAND ${CMAKE_C_COMPILER} -E -P -DUBX_FFI -x c "${UBX_HEADER}" -o "${UBX_CDEF}"
  DEPENDS "${UBX_HEADER}" "${CMAKE_CURRENT_SOURCE_DIR}/../include/ubx/errors.h"
  COMMENT "Generating the LuaJIT FFI header ubx_cdef.h")
add_custom_target(ubx_cdef DEPENDS "${UBX_CDEF}")
add_dependencies(ubx ubx_cdef)
install(FILES "${UBX_CDEF}" DESTINATION lib/ubx)

# The FFI header must parse in LuaJIT and give C's struct layouts.
add_executable(ffi_layout ffi_layout.c)
target_link_libraries(ffi_layout PRIVATE ubx)
set_target_properties(ffi_layout PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
find_program(LUAJIT_EXECUTABLE luajit REQUIRED)
add_test(NAME ubx_cdef_ffi
  COMMAND ${LUAJIT_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/ffi_layout_check.lua" "${UBX_CDEF}" $<TARGET_FILE:ffi_layout>)

# The same, calling into libubx from LuaJIT (not under ASan: luajit would
# have to load the sanitizer runtime first).
add_test(NAME ubx_ffi_calls
  COMMAND ${LUAJIT_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/ffi_layout_check.lua" "${UBX_CDEF}"
    $<TARGET_FILE:ffi_layout> $<TARGET_FILE:ubx>)
set_tests_properties(ubx_ffi_calls PROPERTIES LABELS no-sanitize ENVIRONMENT "UBX_MODULES=${UBX_MODULE_DIR}")

add_subdirectory(testmod)

# The core's set-up paths at N blocks (bench/cases/core-blocks.sh runs it).
add_executable(bench_core_blocks bench_core_blocks.c)
target_link_libraries(bench_core_blocks PRIVATE ubx)
set_target_properties(bench_core_blocks PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

file(GLOB UBX_CORE_TESTS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.c")
list(SORT UBX_CORE_TESTS)
# test_steppath replaces malloc to count allocations: not with the
# sanitizers, which replace it themselves.
if(UBX_SANITIZE)
  list(REMOVE_ITEM UBX_CORE_TESTS "${CMAKE_CURRENT_SOURCE_DIR}/test_steppath.c")
endif()
# test_log opens its node's log ring in /dev/shm: its own, fresh (ISOLATED).
set(UBX_CORE_SHM_TESTS test_log)
foreach(src ${UBX_CORE_TESTS})
  get_filename_component(name "${src}" NAME_WE)
  set(isolated "")
  if(name IN_LIST UBX_CORE_SHM_TESTS)
    set(isolated ISOLATED LABELS shm)
  endif()
  ubx_add_c_test(${name} SOURCES "${src}" testutil.c ${isolated})
  target_compile_definitions(${name} PRIVATE
    UBX_TESTMOD_DIR="${UBX_TESTMOD_DIR}"
    UBX_TEST_SRC_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(${name} ubx_testmods)
endforeach()

# `cmake --build build --target catalog-golden` (make golden) rewrites
# test_catalog's golden file after a deliberate change; no test run can.
add_custom_target(catalog-golden COMMAND test_catalog --write-golden DEPENDS test_catalog
  COMMENT "rewriting runtime/src/testmod/catalog.golden.json")

# The catalog is written as JSON.stringify(catalog, null, 2) + "\n" writes
# it: checked on the golden file by JavaScript itself.
ubx_test_tool(NODE_EXECUTABLE node catalog_json_stringify)
if(NODE_EXECUTABLE)
  add_test(NAME catalog_json_stringify
    COMMAND ${NODE_EXECUTABLE} -e "const s=require('fs').readFileSync(process.argv[1],'utf8');if(JSON.stringify(JSON.parse(s),null,2)+'\\n'!==s){console.error(process.argv[1]+': not in JSON.stringify(x, null, 2) form');process.exit(1)}"
      "${CMAKE_CURRENT_SOURCE_DIR}/testmod/catalog.golden.json")
endif()
# The name index is internal to libubx (not exported): its test builds it in.
target_sources(test_name_index PRIVATE name_index.c)
if(TARGET test_steppath)
  # the allocator counting and the seccomp trap the blocks' step-path tests use
  target_sources(test_steppath PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../blocks/common/steppath.c")
  target_include_directories(test_steppath PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../blocks/common")
  set_tests_properties(test_steppath PROPERTIES LABELS no-sanitize)
endif()
