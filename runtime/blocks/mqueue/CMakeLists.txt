# ubx/mqueue (module mqueue). mq_name.c, the queue-name conventions (with
# md5.c for microblx's), and mq_owner.c, the owner lock, are also compiled
# into tools/ubx-mq.
ubx_add_module(mqueue SOURCES mqueue.c mq_name.c md5.c mq_owner.c ../common/blkcfg.c LIBS rt Threads::Threads)
ubx_add_c_test(test_mqueue SOURCES test_mqueue.c mq_name.c md5.c ../common/blocktest.c
  LIBS rt Threads::Threads LABELS mqueue ISOLATED)
