# ubx/robot_sim (module robot_sim).
ubx_add_module(robot_sim SOURCES robot_sim.c ../kinematics/robot_config.c ../common/blkcfg.c LIBS m)
ubx_add_c_test(test_robot_sim SOURCES test_robot_sim.c ../common/blocktest.c)

# The robot set in a closed loop with the arm of examples/robot: reaches the
# waypoints, and its steps neither allocate (interposed malloc: not under
# the sanitizers, which replace it) nor make a system call (seccomp). Needs
# the kinematics and cart_trajgen modules too.
if(NOT UBX_SANITIZE AND (NOT UBX_BLOCKS OR ("kinematics" IN_LIST UBX_BLOCKS AND "cart_trajgen" IN_LIST UBX_BLOCKS)))
  ubx_add_c_test(test_robot_loop SOURCES test_robot_loop.c ../kinematics/frame.c ../common/blocktest.c
    LIBS m LABELS no-sanitize)
  target_compile_definitions(test_robot_loop PRIVATE
    UBX_ROBOT_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/../../../examples/robot/models")
endif()
