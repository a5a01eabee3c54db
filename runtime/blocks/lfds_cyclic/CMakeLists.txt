# ubx/lfds_cyclic: lock-free SPSC ring iblock (module lfds_cyclic).
include(${CMAKE_CURRENT_SOURCE_DIR}/../trig/trig_chain.cmake)
add_library(spsc_ring STATIC spsc_ring.c)
target_include_directories(spsc_ring PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Hidden: calls from the module stay direct (no PLT) on the step path.
set_target_properties(spsc_ring PROPERTIES C_VISIBILITY_PRESET hidden)
ubx_add_module(lfds_cyclic SOURCES lfds_cyclic.c LIBS spsc_ring ubx_trig_chain)

ubx_add_c_test(test_lfds_cyclic SOURCES test/test_lfds_cyclic.c LIBS trig_test_util Threads::Threads)

# bench/cases/runtime-ring.sh
add_executable(lfds_ring_bench bench/ring_bench.c)
target_link_libraries(lfds_ring_bench PRIVATE trig_bench_util Threads::Threads)
set_target_properties(lfds_ring_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
