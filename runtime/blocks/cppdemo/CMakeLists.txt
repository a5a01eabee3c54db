# ubx/cppdemo (module cppdemo): a block in C++, built like any other; its
# test is C.
ubx_add_module(cppdemo SOURCES cppdemo.cpp)
ubx_add_c_test(test_cppdemo SOURCES test_cppdemo.c ../common/blocktest.c)
