# ubx/saturation_double (module saturation_double).
ubx_add_module(saturation_double SOURCES saturation_double.c ../common/blkcfg.c)
ubx_add_c_test(test_saturation_double SOURCES test_saturation_double.c ../common/blocktest.c)
