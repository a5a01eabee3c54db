# The trigger library (chains, stepping, statistics, config reading) that
# ubx/trig and ubx/ptrig link (lfds_cyclic uses its config reading), the
# test-only probe module and helpers the tests of all three share, and the
# benchmark programs' helpers. Included by each of those folders; defined
# once.
if(NOT TARGET ubx_trig_chain)
  set(_trig_dir "${CMAKE_CURRENT_LIST_DIR}")
  add_library(ubx_trig_chain STATIC
    ${_trig_dir}/trig_chain.c ${_trig_dir}/trig_config.c ${_trig_dir}/trig_cycle.c ${_trig_dir}/trig_tstats.c)
  target_include_directories(ubx_trig_chain PUBLIC ${_trig_dir})
  target_link_libraries(ubx_trig_chain PUBLIC ubx)
  set_target_properties(ubx_trig_chain PROPERTIES C_VISIBILITY_PRESET hidden)

  # Test only: kept out of the module directory (and so out of the catalog);
  # tests load it by path.
  add_library(test_probe MODULE ${_trig_dir}/test/probe.c)
  set_target_properties(test_probe PROPERTIES PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests/modules" C_VISIBILITY_PRESET hidden)
  target_link_libraries(test_probe PRIVATE ubx)
  target_include_directories(test_probe PRIVATE ${_trig_dir}/test)

  add_library(trig_test_util STATIC ${_trig_dir}/test/test_util.c)
  target_include_directories(trig_test_util PUBLIC ${_trig_dir}/test ${_trig_dir})
  target_link_libraries(trig_test_util PUBLIC ubx ${CMAKE_DL_LIBS})
  target_compile_definitions(trig_test_util PRIVATE PROBE_PATH="$<TARGET_FILE:test_probe>")
  add_dependencies(trig_test_util test_probe)

  add_library(trig_bench_util STATIC ${_trig_dir}/bench/bench_util.c)
  target_include_directories(trig_bench_util PUBLIC ${_trig_dir}/bench ${_trig_dir})
  target_link_libraries(trig_bench_util PUBLIC ubx)
endif()
