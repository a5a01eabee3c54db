# A block module built against an installed usc runtime with CMake:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/usr   (or the install's prefix)
#   cmake --build build        -> build/modules/deadband.so
#   UBX_MODULES=build/modules ubx-launch -c system.usc,deploy.usc
cmake_minimum_required(VERSION 3.20)
project(deadband LANGUAGES C)
find_package(ubx 0.1 REQUIRED) # ubx::ubx and ubx_add_module
ubx_add_module(deadband SOURCES deadband.c LIBS m)
