# The ramp family (ubx/ramp_<type>, module ramp_<type>): one source built
# once per element type, with its test built the same way. Each entry is
# SUFFIX:C_TYPE[:UNSIGNED_TYPE]; integer types name the unsigned type of
# their width, in which the ramp wraps around (ramp.c).
set(UBX_RAMP_TYPES
  float:float double:double
  int8:int8_t:uint8_t int16:int16_t:uint16_t int32:int32_t:uint32_t int64:int64_t:uint64_t
  uint8:uint8_t:uint8_t uint16:uint16_t:uint16_t uint32:uint32_t:uint32_t uint64:uint64_t:uint64_t)
foreach(entry ${UBX_RAMP_TYPES})
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 suffix)
  list(GET parts 1 ctype)
  set(defines RAMP_T=${ctype} RAMP_SUFFIX=${suffix})
  list(LENGTH parts n)
  if(n EQUAL 3)
    list(GET parts 2 wrap)
    list(APPEND defines RAMP_WRAP_T=${wrap})
  endif()
  ubx_add_module(ramp_${suffix} SOURCES ramp.c ../common/blkcfg.c DEFINES ${defines})
  ubx_add_c_test(test_ramp_${suffix} SOURCES test_ramp.c ../common/blocktest.c)
  target_compile_definitions(test_ramp_${suffix} PRIVATE ${defines})
endforeach()
