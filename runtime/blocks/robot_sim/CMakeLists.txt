# ubx/robot_sim (module robot_sim).
ubx_add_module(robot_sim SOURCES robot_sim.c ../kinematics/robot_config.c ../common/blkcfg.c LIBS m)
ubx_add_c_test(test_robot_sim SOURCES test_robot_sim.c ../common/blocktest.c)

# The robot set in a closed loop with the arm of examples/robot: reaches the
# waypoints, and its steps neither allocate (interposed malloc: not under
# the sanitizers, which replace it) nor make a system call (seccomp). Needs
# the kinematics and cart_trajgen modules too.
if(NOT UBX_SANITIZE AND (NOT UBX_BLOCKS OR ("kinematics" IN_LIST UBX_BLOCKS AND "cart_trajgen" IN_LIST UBX_BLOCKS)))
  ubx_add_c_test(test_robot_loop SOURCES test_robot_loop.c ../kinematics/frame.c ../common/blocktest.c
    ../common/steppath.c
    LIBS m LABELS no-sanitize)
  target_compile_definitions(test_robot_loop PRIVATE
    UBX_ROBOT_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/robot/models")
endif()

# The examples of examples/robot in ubx-launch, read back with ubx-mq.
set(ROBOT_EXAMPLE_BLOCKS stdtypes trig lfds_cyclic ptrig mqueue robot_sim kinematics cart_trajgen)
set(robot_examples_built ON)
foreach(b ${ROBOT_EXAMPLE_BLOCKS})
  if(UBX_BLOCKS AND NOT b IN_LIST UBX_BLOCKS)
    set(robot_examples_built OFF)
  endif()
endforeach()
if(robot_examples_built AND TARGET ubx-launch AND TARGET ubx-mq)
  get_filename_component(robot_repo_root "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
  add_test(NAME robot_examples COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_robot_examples.sh")
  set_tests_properties(robot_examples PROPERTIES
    ENVIRONMENT "UBX_BUILD=${UBX_OUTPUT_DIR};UBX_ROOT=${robot_repo_root};UBX_MODULES=${UBX_MODULE_DIR}"
    LABELS mqueue TIMEOUT 300)
endif()

# The step cost of kinematics, cart_trajgen and robot_sim against
# math_double's (bench/cases/robot-step.sh). Not a test: figures only.
set(robot_bench_built ON)
foreach(b iconst math_double kinematics cart_trajgen)
  if(UBX_BLOCKS AND NOT b IN_LIST UBX_BLOCKS)
    set(robot_bench_built OFF)
  endif()
endforeach()
if(robot_bench_built)
  add_executable(bench_robot_step bench_robot_step.c ../common/blocktest.c)
  target_link_libraries(bench_robot_step PRIVATE ubx)
  target_compile_definitions(bench_robot_step PRIVATE
    UBX_ROBOT_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/robot/models")
  set_target_properties(bench_robot_step PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endif()
