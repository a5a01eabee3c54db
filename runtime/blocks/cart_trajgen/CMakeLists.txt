# ubx/cart_trajgen (module cart_trajgen).
ubx_add_module(cart_trajgen SOURCES cart_trajgen.c ../kinematics/frame.c ../kinematics/robot_config.c
  ../common/blkcfg.c LIBS m)
ubx_add_c_test(test_cart_trajgen SOURCES test_cart_trajgen.c ../kinematics/frame.c ../common/blocktest.c LIBS m)
