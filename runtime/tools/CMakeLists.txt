# One folder per tool (ubx-modinfo, ubx-log, ubx-mq, ...), each with its own
# CMakeLists.txt.
file(GLOB UBX_TOOL_DIRS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT UBX_TOOL_DIRS)
foreach(dir ${UBX_TOOL_DIRS})
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
