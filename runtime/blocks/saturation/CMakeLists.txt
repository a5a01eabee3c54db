# The saturation family (module saturation_<type>): one source built once
# per element type, with its test built the same way. Each entry is
# MODULE_SUFFIX:C_TYPE:BLOCK[:integer]; the block types are microblx's
# (ubx/saturation_float, ubx/saturation_double, ubx/sat_int32, ubx/sat_int64).
set(UBX_SAT_TYPES
  float:float:saturation_float double:double:saturation_double
  int32:int32_t:sat_int32:integer int64:int64_t:sat_int64:integer)
foreach(entry ${UBX_SAT_TYPES})
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 suffix)
  list(GET parts 1 ctype)
  list(GET parts 2 block)
  set(defines SAT_T=${ctype} SAT_BLOCK=${block} SAT_MODULE=saturation_${suffix})
  list(LENGTH parts n)
  if(n EQUAL 4)
    list(APPEND defines SAT_INTEGER=1)
  endif()
  ubx_add_module(saturation_${suffix} SOURCES saturation.c ../common/blkcfg.c DEFINES ${defines})
  ubx_add_c_test(test_saturation_${suffix} SOURCES test_saturation.c ../common/blocktest.c)
  target_compile_definitions(test_saturation_${suffix} PRIVATE ${defines})
endforeach()
