# SPDX-License-Identifier: MIT
# Cross toolchain for the core on a Cortex-M with the GNU Arm Embedded
# compiler (Debian gcc-arm-none-eabi):
#   cmake -S . -B b -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake -DTIRE_CPU=cortex-m4f
# TIRE_CPU: cortex-m4f (hard float, the float core) or cortex-m0 (soft float:
# build the integer node, -DTIRE_NODE_INTEGER=ON, docs/fixed-point.md).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
# No target C runtime is linked at configure time: a static library is what
# CMake's compiler checks build, so they pass without startup code.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(TIRE_CPU "cortex-m4f" CACHE STRING "Target core: cortex-m4f or cortex-m0")
set_property(CACHE TIRE_CPU PROPERTY STRINGS cortex-m4f cortex-m0)
# The toolchain file is read again for every try-compile: pass the choice on.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES TIRE_CPU)
if(TIRE_CPU STREQUAL "cortex-m4f")
    set(_tire_cpu_flags "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
elseif(TIRE_CPU STREQUAL "cortex-m0")
    set(_tire_cpu_flags "-mcpu=cortex-m0 -mthumb -mfloat-abi=soft")
else()
    message(FATAL_ERROR "TIRE_CPU must be cortex-m4f or cortex-m0, not '${TIRE_CPU}'")
endif()
set(CMAKE_C_FLAGS_INIT "${_tire_cpu_flags} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${_tire_cpu_flags} -ffunction-sections -fdata-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
