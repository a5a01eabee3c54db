# ubx/ptrig: active trigger (module ptrig), stepping with the chain library of trig.
include(${CMAKE_CURRENT_SOURCE_DIR}/../trig/trig_chain.cmake)
ubx_add_module(ptrig SOURCES ptrig.c LIBS ubx_trig_chain Threads::Threads)

# Runs SCHED_FIFO/SCHED_RR threads for real (label rt); it also runs normally.
ubx_add_c_test(test_ptrig SOURCES test/test_ptrig.c LIBS trig_test_util Threads::Threads LABELS rt)
target_include_directories(test_ptrig PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# bench/cases/runtime-jitter.sh: a stamping block (kept out of the module
# directory and the catalog) and the program that runs it under a ptrig.
add_library(bench_stamp MODULE bench/stamp.c)
set_target_properties(bench_stamp PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench/modules" C_VISIBILITY_PRESET hidden)
target_link_libraries(bench_stamp PRIVATE ubx)
add_executable(ptrig_jitter_bench bench/jitter_bench.c)
target_include_directories(ptrig_jitter_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_link_libraries(ptrig_jitter_bench PRIVATE trig_bench_util ${CMAKE_DL_LIBS})
target_compile_definitions(ptrig_jitter_bench PRIVATE STAMP_PATH="$<TARGET_FILE:bench_stamp>")
add_dependencies(ptrig_jitter_bench bench_stamp)
set_target_properties(ptrig_jitter_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
