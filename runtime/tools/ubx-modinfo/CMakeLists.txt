# ubx-modinfo: the block catalog of modules (JSON for the editor, or text).
add_executable(ubx-modinfo ubx-modinfo.c)
target_link_libraries(ubx-modinfo PRIVATE ubx)
install(TARGETS ubx-modinfo RUNTIME DESTINATION bin)

# The tool on the core's test module gives the catalog golden file; unknown
# modules and options fail naming them.
add_test(NAME ubx_modinfo
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_modinfo.sh $<TARGET_FILE:ubx-modinfo>
    "${UBX_TESTMOD_DIR}/testmod.so" "${CMAKE_CURRENT_SOURCE_DIR}/../../src/testmod/catalog.golden.json")
set_tests_properties(ubx_modinfo PROPERTIES ENVIRONMENT "UBX_MODULES=${UBX_MODULE_DIR}")
