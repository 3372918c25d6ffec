# SPDX-License-Identifier: MIT
# The core library as a CMake package: one static library per numeric
# variant (tire::core_f32, tire::core_f64, tire::core_f32_qnode), each with its
# own export file and pkg-config file, so that variants installed into one
# prefix sit side by side under one find_package(tire); tire::core is the
# variant the consumer asks for with TIRE_REAL (float unless set). The Makefile
# stays the project's test driver; this file is what a firmware build consumes.
cmake_minimum_required(VERSION 3.13)

# The project version is the core's API version in tire.h (one source).
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/core/tire.h" _tire_version_lines
     REGEX "^#define TIRE_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_line IN LISTS _tire_version_lines)
    if(_line MATCHES "^#define TIRE_VERSION_(MAJOR|MINOR|PATCH) ([0-9]+)")
        set(_tire_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
    endif()
endforeach()
project(tire VERSION ${_tire_MAJOR}.${_tire_MINOR}.${_tire_PATCH} LANGUAGES C)
include(GNUInstallDirs)
# An unset build type would build the core without optimisation.
if(NOT CMAKE_CONFIGURATION_TYPES AND NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (empty: Release)" FORCE)
endif()

set(TIRE_REAL "float" CACHE STRING "Numeric type of the core: float (firmware) or double (host reference)")
set_property(CACHE TIRE_REAL PROPERTY STRINGS float double)
option(TIRE_WITH_DEFAULT_MODEL "Link the committed LSSVM model (gen/tire_lssvm_model.c) into the library" ON)
option(TIRE_MODEL_M0 "With TIRE_WITH_DEFAULT_MODEL: link the Cortex-M0's map (gen/m0/, 14 support vectors) as tire_lssvm_default instead" OFF)
option(TIRE_NODE_INTEGER "Build the node module (tire_node.h) as the integer node (TIRE_NODE_Q=1, no floating point)" OFF)

if(TIRE_REAL STREQUAL "float")
    set(_tire_double 0)
    set(_tire_suffix f32)
elseif(TIRE_REAL STREQUAL "double")
    set(_tire_double 1)
    set(_tire_suffix f64)
else()
    message(FATAL_ERROR "TIRE_REAL must be float or double, not '${TIRE_REAL}'")
endif()

# The integer node changes tire_node.h's structs and link names (_q): it
# travels with the target, and the library's name says it.
if(TIRE_NODE_INTEGER)
    set(_tire_node_q 1)
    set(_tire_variant "${_tire_suffix}_qnode")
else()
    set(_tire_node_q 0)
    set(_tire_variant "${_tire_suffix}")
endif()
string(REPLACE "_" "-" _tire_libname "tire-${_tire_variant}")

file(GLOB _tire_core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/core/*/*.c")
# The public headers; the others in core/ are internal to the library.
set(_tire_public_headers core/tire.h core/tire_abi.h core/tire_lssvm.h core/tire_q.h core/tire_can.h core/tire_j1939.h core/tire_node.h core/tire_soil_id.h)
if(TIRE_WITH_DEFAULT_MODEL AND TIRE_MODEL_M0)
    list(APPEND _tire_core_sources "${CMAKE_CURRENT_LIST_DIR}/gen/m0/tire_lssvm_model.c")
elseif(TIRE_WITH_DEFAULT_MODEL)
    list(APPEND _tire_core_sources "${CMAKE_CURRENT_LIST_DIR}/gen/tire_lssvm_model.c")
endif()

add_library(tire_core STATIC ${_tire_core_sources})
add_library(tire::core ALIAS tire_core)
set_target_properties(tire_core PROPERTIES
    OUTPUT_NAME "${_tire_libname}"
    C_STANDARD 99
    C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF
    EXPORT_NAME "core_${_tire_variant}")
# TIRE_REAL_DOUBLE changes the ABI: it travels with the target to every consumer.
target_compile_definitions(tire_core PUBLIC TIRE_REAL_DOUBLE=${_tire_double} TIRE_NODE_Q=${_tire_node_q})
target_include_directories(tire_core PUBLIC
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/core>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tire>")
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(tire_core PRIVATE -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Werror)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS tire_core EXPORT tireTargets ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES ${_tire_public_headers} DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/tire")
install(EXPORT tireTargets NAMESPACE tire:: FILE "${_tire_libname}-targets.cmake"
    DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/tire")
configure_package_config_file(cmake/tireConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/tireConfig.cmake"
    INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/tire")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/tireConfigVersion.cmake"
    COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/tireConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/tireConfigVersion.cmake"
    DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/tire")
configure_file(cmake/tire.pc.in "${CMAKE_CURRENT_BINARY_DIR}/${_tire_libname}.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/${_tire_libname}.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
