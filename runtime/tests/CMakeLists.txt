# Tests of the runtime as a whole (launcher, tools, examples). Unit tests sit
# beside the code they test (src/, blocks/<name>/).
add_executable(test_toolchain test_toolchain.c)
add_test(NAME toolchain COMMAND test_toolchain)
