# SPDX-License-Identifier: MIT
# This repository as a Zephyr module (docs/porting.md "Zephyr"): list its path
# in ZEPHYR_EXTRA_MODULES or in the west manifest, then set CONFIG_TIRE=y.
name: tire
build:
  cmake: zephyr
  kconfig: zephyr/Kconfig
