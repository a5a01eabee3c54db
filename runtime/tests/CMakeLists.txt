# Tests of the runtime as a whole (launcher, tools, examples). Unit tests sit
# beside the code they test (src/, blocks/<name>/).
add_executable(test_toolchain test_toolchain.c)
add_test(NAME toolchain COMMAND test_toolchain)

# The launcher tests are shell scripts driving the real ubx-launch, modules,
# threads and message queues (runtime/tests/launcher/*.sh).
if(TARGET ubx-launch)
  get_filename_component(UBX_REPO_ROOT "${CMAKE_SOURCE_DIR}/.." ABSOLUTE)
  set(UBX_LAUNCH_TEST_ENV
    "UBX_BUILD=${UBX_OUTPUT_DIR}" "UBX_ROOT=${UBX_REPO_ROOT}" "UBX_MODULES=${UBX_MODULE_DIR}")
  set(UBX_LAUNCH_TESTS bad lifecycle validate mlockall file_paths)
  if(EXISTS "${UBX_REPO_ROOT}/shared-schema/vectors")
    list(APPEND UBX_LAUNCH_TESTS vectors)
  endif()
  # The examples need every block they use, and ubx-mq to read them back.
  if(NOT UBX_BLOCKS AND TARGET ubx-mq)
    list(APPEND UBX_LAUNCH_TESTS examples faults microblx_examples all_uscs)
  endif()
  foreach(t ${UBX_LAUNCH_TESTS})
    add_test(NAME launch_${t}
      COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/launcher/${t}.sh")
    set_tests_properties(launch_${t} PROPERTIES
      ENVIRONMENT "${UBX_LAUNCH_TEST_ENV}"
      TIMEOUT 300)
  endforeach()
  # mlockall would lock the sanitizers' shadow memory too (terabytes).
  set_tests_properties(launch_mlockall PROPERTIES LABELS no-sanitize)

  # The instantiation layer on its own, without blockdiagram's checks in
  # front: plain luajit with libubx loaded through the FFI. Under ASan the
  # sanitizer runtime would have to come first in the luajit process, which
  # the uninstrumented luajit binary cannot do, hence no-sanitize; the
  # shell tests above run the same code inside ubx-launch under ASan.
  find_program(UBX_LUAJIT luajit)
  if(UBX_LUAJIT)
    add_test(NAME launch_instantiate
      COMMAND ${UBX_LUAJIT} "${CMAKE_CURRENT_SOURCE_DIR}/launcher/test_instantiate.lua" "${UBX_LUA_DIR}")
    set_tests_properties(launch_instantiate PROPERTIES
      ENVIRONMENT "UBX_CDEF=${UBX_OUTPUT_DIR}/lib/ubx/ubx_cdef.h;UBX_LIB=$<TARGET_FILE:ubx>;UBX_MODULES=${UBX_MODULE_DIR}"
      LABELS no-sanitize TIMEOUT 60)
    # The core's init check of declared constraints against bd.check's
    # messages on the constraint-* vectors.
    add_test(NAME launch_init_constraints
      COMMAND ${UBX_LUAJIT} "${CMAKE_CURRENT_SOURCE_DIR}/launcher/test_init_constraints.lua" "${UBX_LUA_DIR}"
        "${UBX_REPO_ROOT}/shared-schema/vectors")
    set_tests_properties(launch_init_constraints PROPERTIES
      ENVIRONMENT "UBX_CDEF=${UBX_OUTPUT_DIR}/lib/ubx/ubx_cdef.h;UBX_LIB=$<TARGET_FILE:ubx>;UBX_MODULES=${UBX_MODULE_DIR}"
      LABELS no-sanitize TIMEOUT 60)
  endif()

  # examples/catalog.json is generated from every module; only a full build
  # has them all.
  if(NOT UBX_BLOCKS AND TARGET ubx-modinfo)
    add_custom_target(catalog
      COMMAND ${CMAKE_COMMAND} -E env ${UBX_LAUNCH_TEST_ENV}
        bash "${CMAKE_CURRENT_SOURCE_DIR}/launcher/catalog.sh" write "${UBX_REPO_ROOT}/examples/catalog.json"
      COMMENT "Writing examples/catalog.json"
      VERBATIM)
    add_test(NAME catalog_fresh
      COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/launcher/catalog.sh" check "${UBX_REPO_ROOT}/examples/catalog.json")
    set_tests_properties(catalog_fresh PROPERTIES ENVIRONMENT "${UBX_LAUNCH_TEST_ENV}" TIMEOUT 60)
  endif()
endif()
