# ubx/kinematics (module kinematics): URDF parsing with expat.
find_package(EXPAT REQUIRED)
ubx_add_module(kinematics SOURCES kinematics.c urdf.c chain.c frame.c robot_config.c ../common/blkcfg.c
  LIBS EXPAT::EXPAT m)
ubx_add_c_test(test_kinematics SOURCES test_kinematics.c frame.c ../common/blocktest.c LIBS m)

# The URDF reader under libFuzzer (sanitizer build only).
ubx_add_fuzzer(urdf SOURCES fuzz_urdf.c urdf.c LIBS ubx EXPAT::EXPAT m
  CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/urdf")
