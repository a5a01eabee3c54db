# ubx/threshold and its struct thres_event (module threshold; stdtypes first).
ubx_add_module(threshold SOURCES threshold.c)
ubx_add_c_test(test_threshold SOURCES test_threshold.c ../common/blocktest.c)
