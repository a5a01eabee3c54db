# ubx/simple_fifo (module simple_fifo), microblx's example FIFO iblock, lock-free.
ubx_add_module(simple_fifo SOURCES simple_fifo.c)
ubx_add_c_test(test_simple_fifo SOURCES test_simple_fifo.c ../common/blocktest.c LIBS Threads::Threads)
