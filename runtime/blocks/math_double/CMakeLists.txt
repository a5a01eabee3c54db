# ubx/math_double (module math_double).
ubx_add_module(math_double SOURCES math_double.c ../common/blkcfg.c LIBS m)
ubx_add_c_test(test_math_double SOURCES test_math_double.c ../common/blocktest.c LIBS m)
