# ubx/cconst (module cconst). blkcfg.c (config accessors) and blocktest.c
# (test helpers) live here and are shared by the other standard blocks.
ubx_add_module(cconst SOURCES cconst.c blkcfg.c)
ubx_add_c_test(test_cconst SOURCES test_cconst.c blocktest.c)

# Step path: no allocation (interposed malloc) and no system call (seccomp
# strict mode) in the standard cblocks. ASan replaces malloc: not there.
ubx_add_c_test(test_step_path SOURCES test_step_path.c blocktest.c LABELS no-sanitize)
