# Module stdtypes: the basic types every other module builds on.
ubx_add_module(stdtypes SOURCES stdtypes.c)

file(GLOB STDTYPES_TESTS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.c")
foreach(src ${STDTYPES_TESTS})
  get_filename_component(name "${src}" NAME_WE)
  ubx_add_c_test(stdtypes_${name} SOURCES "${src}")
  add_dependencies(stdtypes_${name} stdtypes)
endforeach()
