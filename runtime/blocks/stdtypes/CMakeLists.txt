# Module stdtypes: the basic types every other module builds on.
ubx_add_module(stdtypes SOURCES stdtypes.c)

# Its test uses the core's test fixtures (runtime/src/testutil.c).
ubx_add_c_test(test_stdtypes SOURCES test_stdtypes.c ${CMAKE_CURRENT_SOURCE_DIR}/../../src/testutil.c)
target_include_directories(test_stdtypes PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../../src")
target_compile_definitions(test_stdtypes PRIVATE UBX_TESTMOD_DIR="${UBX_TESTMOD_DIR}")
add_dependencies(test_stdtypes stdtypes)
