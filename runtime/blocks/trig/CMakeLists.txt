# ubx/trig: passive trigger (module trig); the chain library is shared with ptrig.
include(${CMAKE_CURRENT_SOURCE_DIR}/trig_chain.cmake)
ubx_add_module(trig SOURCES trig.c LIBS ubx_trig_chain)

ubx_add_c_test(test_trig SOURCES test/test_trig.c LIBS trig_test_util)

# bench/cases/runtime-step.sh
add_executable(trig_step_bench bench/step_bench.c bench/step_ref.c)
target_link_libraries(trig_step_bench PRIVATE trig_bench_util)
set_target_properties(trig_step_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
