# ubx/robot_can (module robot_can), the SocketCAN joint driver (docs/robot-can.md).
ubx_add_module(robot_can SOURCES robot_can.c can_pdo.c ../common/blkcfg.c LIBS m)

# Host tests: the protocol and scaling; the configs and the interface checks
# (on a kernel without CAN the interface error is "no SocketCAN").
ubx_add_c_test(test_can_pdo SOURCES test_can_pdo.c can_pdo.c LIBS m)
ubx_add_c_test(test_robot_can SOURCES test_robot_can.c ../common/blocktest.c)

# Programs of the qemu test, run inside the guest on vcan0: the motor
# controllers' side, and the step-path check of the driver.
add_executable(joint_sim joint_sim.c can_pdo.c)
target_link_libraries(joint_sim PRIVATE m)
add_executable(test_robot_can_steppath test_robot_can_steppath.c can_pdo.c ../common/blocktest.c
  ../common/steppath.c)
target_link_libraries(test_robot_can_steppath PRIVATE ubx m)
set_target_properties(test_robot_can_steppath PROPERTIES ENABLE_EXPORTS ON)
add_executable(test_robot_can_faults test_robot_can_faults.c can_pdo.c ../common/blocktest.c)
target_link_libraries(test_robot_can_faults PRIVATE ubx m)
set_target_properties(joint_sim test_robot_can_steppath test_robot_can_faults PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

# The driver against a real SocketCAN (vcan) in a qemu guest
# (runtime/tests/qemu/qemu-run.sh). Not under ASan: the guest has no
# sanitizer runtime set up, and the step-path check replaces malloc. Its
# system needs other blocks (cconst, ptrig, mqueue): only in a full build.
# Its limits (test_qemu.sh -t 900, CTest 960 s) are generous: under TCG on
# a loaded 2-core host a run took from ~40 s to over 330 s (load 30, beside
# stress-ng); every wait in the guest is for an event, so a limit only ends
# a run that hangs.
ubx_test_tool(UBX_QEMU qemu-system-x86_64 robot_can_qemu)
if(UBX_QEMU AND NOT UBX_BLOCKS AND TARGET ubx-launch AND TARGET ubx-mq)
  add_test(NAME robot_can_qemu
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_qemu.sh")
  set_tests_properties(robot_can_qemu PROPERTIES
    ENVIRONMENT "UBX_BUILD=${UBX_OUTPUT_DIR};UBX_QEMU_RUN=${CMAKE_SOURCE_DIR}/tests/qemu/qemu-run.sh"
    LABELS "qemu;no-sanitize" TIMEOUT 960)
endif()

# examples/robot-can (real hardware on can0): -validate accepts it alone and
# with its deployment (nothing is initialised, so no CAN is needed). It
# imports trig, mqueue and ptrig: only in a full build.
if(NOT UBX_BLOCKS AND TARGET ubx-launch)
  get_filename_component(UBX_RCAN_EXAMPLE "${CMAKE_SOURCE_DIR}/../examples/robot-can" ABSOLUTE)
  add_test(NAME robot_can_example_validate
    COMMAND bash -c "set -e; for f in system.usc system.usc,deploy.usc; do
        out=\"$(\"$0\" -validate -c \"$f\")\"; [ \"$out\" = \"$f: valid\" ] || { echo \"-validate $f: $out\"; exit 1; }
      done" "$<TARGET_FILE:ubx-launch>")
  set_tests_properties(robot_can_example_validate PROPERTIES
    WORKING_DIRECTORY "${UBX_RCAN_EXAMPLE}" ENVIRONMENT "UBX_MODULES=${UBX_MODULE_DIR}" TIMEOUT 60)
endif()

# The wire protocol's decoding under libFuzzer (sanitizer build only).
ubx_add_fuzzer(can_pdo SOURCES fuzz_can_pdo.c can_pdo.c
  CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/can_pdo")
