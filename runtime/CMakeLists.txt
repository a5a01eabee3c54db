# The usc runtime: C11 core library (libubx), standard block modules,
# the LuaJIT launcher and tools. Binaries land in <build>/bin, modules and
# libraries in <build>/lib, the Lua code in <build>/share/ubx/lua (a link),
# so the build tree has the layout of an install (cmake --install, make
# package: packaging/, docs/install.md) and runs as one.
cmake_minimum_required(VERSION 3.20)
project(ubx_runtime VERSION 0.1.0 LANGUAGES C)

# C++ is for blocks written in C++ (blocks/cppdemo); the compiler of the
# same family as the C one, so that the sanitizer build links one runtime.
if(NOT CMAKE_CXX_COMPILER AND NOT DEFINED ENV{CXX} AND CMAKE_C_COMPILER_ID MATCHES "Clang")
  find_program(UBX_CLANGXX NAMES clang++ REQUIRED)
  set(CMAKE_CXX_COMPILER "${UBX_CLANGXX}")
endif()
enable_language(CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(UBX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Where the output goes: bin/ for programs, lib/ for modules and libubx.
set(UBX_OUTPUT_DIR "${CMAKE_BINARY_DIR}" CACHE PATH "Root of bin/ and lib/")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${UBX_OUTPUT_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${UBX_OUTPUT_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${UBX_OUTPUT_DIR}/lib")
set(UBX_MODULE_DIR "${UBX_OUTPUT_DIR}/lib/ubx/modules")
set(UBX_LUA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/lua")
# An install is relocatable: programs find libubx beside them, the rest is
# found at run time relative to the program or library (never a path fixed
# here). What is not named otherwise belongs to the runtime package.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)

# A strict warning set, errors on any warning; the same flags for gcc and
# clang (the C-only ones only for C; C++ omits fields of a designated
# initializer as C does without g++ warning of each, as C compilers don't).
add_compile_options(
  -Wall -Wextra -Werror -Wshadow -Wpointer-arith -Wcast-align -Wwrite-strings
  -Wundef -Wformat=2 -Wvla -Wno-unused-parameter
  $<$<COMPILE_LANGUAGE:C>:-Wmissing-prototypes> $<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes>
  $<$<COMPILE_LANGUAGE:C>:-Wold-style-definition>
  $<$<COMPILE_LANGUAGE:CXX>:-Wno-missing-field-initializers>)
add_compile_definitions(_GNU_SOURCE)
# Calls into libubx from modules and programs (ubx_port_write on every
# block step) go through the GOT directly instead of a PLT stub: one jump
# less per call, and no lazy binding on the step path.
add_compile_options(-fno-plt)

if(UBX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # UBSan's vptr check needs its C++ runtime, which the C programs that
  # load a C++ module (ubx-launch, the tests) do not link.
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize=vptr>)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LUAJIT REQUIRED IMPORTED_TARGET luajit)
find_package(Threads REQUIRED)

enable_testing()
include(cmake/UbxModule.cmake)
include(cmake/UbxTestTool.cmake)
include(cmake/UbxFuzz.cmake)

# UBX_BLOCKS: the block folders to build (default: every folder under
# blocks/). Setting it lets one part be built while another is in progress.
set(UBX_BLOCKS "" CACHE STRING "Block folders to build (empty: all)")

# One CMakeLists.txt per part; each standard block lives in blocks/<name>/.
foreach(part src lua launcher tools tests packaging)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt")
    add_subdirectory(${part})
  endif()
endforeach()
if(UBX_BLOCKS)
  set(UBX_BLOCK_DIRS "")
  foreach(b ${UBX_BLOCKS})
    list(APPEND UBX_BLOCK_DIRS "${CMAKE_CURRENT_SOURCE_DIR}/blocks/${b}")
  endforeach()
else()
  file(GLOB UBX_BLOCK_DIRS LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/blocks/*")
  list(SORT UBX_BLOCK_DIRS)
endif()
foreach(dir ${UBX_BLOCK_DIRS})
  if(EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()

# The tests a missing optional tool left out (cmake/UbxTestTool.cmake).
ubx_write_tests_left_out()
