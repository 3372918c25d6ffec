# SPDX-License-Identifier: MIT
# The core as a Zephyr library (docs/porting.md "Zephyr"). The numeric type
# and the node's number type change the ABI (core/tire_abi.h), so they are
# global definitions: the application that includes tire.h must see the
# same TIRE_REAL_DOUBLE and TIRE_NODE_Q.
if(CONFIG_TIRE)
  set(TIRE_ROOT ${ZEPHYR_CURRENT_MODULE_DIR})
  file(GLOB TIRE_CORE_SOURCES ${TIRE_ROOT}/core/*/*.c)
  zephyr_library_named(tire)
  zephyr_library_sources(${TIRE_CORE_SOURCES})
  if(CONFIG_TIRE_DEFAULT_MODEL AND CONFIG_TIRE_MODEL_M0)
    zephyr_library_sources(${TIRE_ROOT}/gen/m0/tire_lssvm_model.c)
  else()
    zephyr_library_sources_ifdef(CONFIG_TIRE_DEFAULT_MODEL ${TIRE_ROOT}/gen/tire_lssvm_model.c)
  endif()
  zephyr_include_directories(${TIRE_ROOT}/core)
  if(CONFIG_TIRE_NODE_Q)
    zephyr_compile_definitions(TIRE_NODE_Q=1)
  endif()
  if(CONFIG_TIRE_REAL_DOUBLE)
    zephyr_compile_definitions(TIRE_REAL_DOUBLE=1)
  else()
    zephyr_compile_definitions(TIRE_REAL_DOUBLE=0)
  endif()
endif()
