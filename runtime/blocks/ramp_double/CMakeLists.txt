# ubx/ramp_double (module ramp_double).
ubx_add_module(ramp_double SOURCES ramp_double.c ../common/blkcfg.c)
ubx_add_c_test(test_ramp_double SOURCES test_ramp_double.c ../common/blocktest.c)
