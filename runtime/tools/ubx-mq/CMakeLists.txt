# ubx-mq: read and write the POSIX message queues of ubx/mqueue from a shell.
# The queue-name convention is compiled in from the mqueue block, so the two
# cannot disagree.
add_executable(ubx-mq main.c mq_find.c json_parse.c json_print.c value_json.c
  ${CMAKE_CURRENT_SOURCE_DIR}/../../blocks/mqueue/mq_name.c
  ${CMAKE_CURRENT_SOURCE_DIR}/../../blocks/mqueue/md5.c
  ${CMAKE_CURRENT_SOURCE_DIR}/../../blocks/mqueue/mq_owner.c)
target_link_libraries(ubx-mq PRIVATE ubx m rt)
install(TARGETS ubx-mq RUNTIME DESTINATION bin)

# The tool against real queues held by ubx/mqueue blocks of the test itself
# (needs the mqueue, cconst and random modules).
ubx_add_c_test(test_ubx_mq SOURCES test_ubx_mq.c ../../blocks/common/blocktest.c LIBS rt LABELS mqueue ISOLATED)
target_compile_definitions(test_ubx_mq PRIVATE UBX_MQ_BIN="$<TARGET_FILE:ubx-mq>")
add_dependencies(test_ubx_mq ubx-mq)

ubx_add_c_test(test_json SOURCES test_json.c json_parse.c json_print.c ../../blocks/common/blocktest.c LIBS m)

# ubx-mq against a running ubx-launch (imported and exported queues); needs
# these block folders built (UBX_BLOCKS may leave some out).
set(UBX_MQ_LAUNCH_BLOCKS stdtypes ptrig mqueue saturation_double)
set(UBX_MQ_LAUNCH_OK TRUE)
if(UBX_BLOCKS)
  foreach(b ${UBX_MQ_LAUNCH_BLOCKS})
    if(NOT b IN_LIST UBX_BLOCKS)
      set(UBX_MQ_LAUNCH_OK FALSE)
    endif()
  endforeach()
endif()
if(TARGET ubx-launch AND UBX_MQ_LAUNCH_OK)
  add_test(NAME test_ubx_mq_launch
    COMMAND ${UBX_ISOLATED} bash "${CMAKE_CURRENT_SOURCE_DIR}/test_launch.sh" $<TARGET_FILE:ubx-launch> $<TARGET_FILE:ubx-mq>)
  set_tests_properties(test_ubx_mq_launch PROPERTIES
    ENVIRONMENT "UBX_MODULES=${UBX_MODULE_DIR}" TIMEOUT 120 LABELS mqueue)
  # the same with the node naming its queues as microblx does
  add_test(NAME test_ubx_mq_launch_microblx
    COMMAND ${UBX_ISOLATED} bash "${CMAKE_CURRENT_SOURCE_DIR}/test_launch.sh" $<TARGET_FILE:ubx-launch> $<TARGET_FILE:ubx-mq> microblx)
  set_tests_properties(test_ubx_mq_launch_microblx PROPERTIES
    ENVIRONMENT "UBX_MODULES=${UBX_MODULE_DIR}" TIMEOUT 120 LABELS mqueue)
endif()

# libFuzzer harnesses of the JSON reader and the value encoding (sanitizer
# build only), each with its seed corpus under fuzz/.
ubx_add_fuzzer(mq_json SOURCES fuzz_json.c json_parse.c json_print.c LIBS m
  CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/json")
ubx_add_fuzzer(value_json SOURCES fuzz_value_json.c json_parse.c json_print.c value_json.c LIBS ubx m
  CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/value_json")
if(TARGET fuzz_value_json)
  set_tests_properties(fuzz_value_json PROPERTIES ENVIRONMENT "UBX_MODULES=${UBX_MODULE_DIR}")
endif()
