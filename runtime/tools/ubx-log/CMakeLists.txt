# ubx-log: follow a node's real-time log ring from a shell.
add_executable(ubx-log ubx-log.c)
target_link_libraries(ubx-log PRIVATE ubx)
install(TARGETS ubx-log RUNTIME DESTINATION bin)

ubx_add_c_test(test_ubx_log SOURCES test_ubx_log.c LABELS shm ISOLATED)
target_compile_definitions(test_ubx_log PRIVATE UBX_LOG_BIN="$<TARGET_FILE:ubx-log>")
add_dependencies(test_ubx_log ubx-log)
target_include_directories(test_ubx_log PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../../src")
