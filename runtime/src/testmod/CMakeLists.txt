# Modules for the core's own tests only; they land outside the module
# directory so that ubx-modinfo and the catalog never see them.
set(UBX_TESTMOD_DIR "${CMAKE_BINARY_DIR}/tests/modules" CACHE INTERNAL "Modules built for tests only")
add_custom_target(ubx_testmods)
foreach(mod testmod failmod noinit depmod)
  add_library(${mod} MODULE ${mod}.c)
  set_target_properties(${mod} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${UBX_TESTMOD_DIR}"
    C_VISIBILITY_PRESET hidden)
  target_link_libraries(${mod} PRIVATE ubx)
  add_dependencies(ubx_testmods ${mod})
endforeach()
