# ubx/random and struct random_config (module random).
ubx_add_module(random SOURCES random.c ../common/blkcfg.c)
ubx_add_c_test(test_random SOURCES test_random.c ../common/blocktest.c)
