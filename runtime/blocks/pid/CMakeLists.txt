# ubx/pid (module pid).
ubx_add_module(pid SOURCES pid.c ../common/blkcfg.c)
ubx_add_c_test(test_pid SOURCES test_pid.c ../common/blocktest.c)
