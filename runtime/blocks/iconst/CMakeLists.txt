# ubx/iconst (module iconst).
ubx_add_module(iconst SOURCES iconst.c ../common/blkcfg.c)
ubx_add_c_test(test_iconst SOURCES test_iconst.c ../common/blocktest.c)
