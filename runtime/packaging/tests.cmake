# The tests of an install (runtime/packaging/test/*.sh): each installs the
# build tree into a temporary prefix itself and runs from there with the
# checkout and the build tree hidden. Not under the sanitizers (an install
# is the release build's).
if(NOT UBX_SANITIZE AND NOT UBX_BLOCKS AND TARGET ubx-launch AND TARGET ubx-mq AND TARGET ubx-modinfo)
  set(UBX_PACKAGING_TEST_ENV "UBX_ROOT=${UBX_REPO_ROOT};UBX_BUILD=${UBX_OUTPUT_DIR}")
  foreach(t install out_of_tree genblock service deb)
    add_test(NAME packaging_${t} COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test/test_${t}.sh")
    set_tests_properties(packaging_${t} PROPERTIES
      ENVIRONMENT "${UBX_PACKAGING_TEST_ENV}" LABELS "packaging;no-sanitize" TIMEOUT 300)
  endforeach()
endif()
