# ubx/robot_sim (module robot_sim).
ubx_add_module(robot_sim SOURCES robot_sim.c ../kinematics/robot_config.c ../common/blkcfg.c LIBS m)
ubx_add_c_test(test_robot_sim SOURCES test_robot_sim.c ../common/blocktest.c)
