# ubx/hexdump (module hexdump).
ubx_add_module(hexdump SOURCES hexdump.c)
ubx_add_c_test(test_hexdump SOURCES test_hexdump.c ../common/blocktest.c)
