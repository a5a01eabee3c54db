# ubx/cconst (module cconst).
ubx_add_module(cconst SOURCES cconst.c ../common/blkcfg.c)
ubx_add_c_test(test_cconst SOURCES test_cconst.c ../common/blocktest.c)

# Step path: no allocation (interposed malloc) and no system call (seccomp
# trap, common/steppath) in the standard cblocks. ASan replaces malloc: not there.
ubx_add_c_test(test_step_path SOURCES test_step_path.c ../common/blocktest.c ../common/steppath.c
  LABELS no-sanitize)
