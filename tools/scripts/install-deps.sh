#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian packages the tests, benchmarks and figures need (as
# root). The package lists live in tools/run, next to the commands that need them.
set -eu
exec bash "$(dirname "$0")/../run" deps test
