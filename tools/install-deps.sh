#!/usr/bin/env bash
# Debian packages the build, the tests and the figures need (run as root).
set -eu
packages="build-essential gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi gnuplot-nox
          user-mode-linux kmod can-utils iproute2 valgrind qemu-system-arm
          clang libclang-rt-14-dev cmake pkg-config g++ gcc-multilib cppcheck clang-tidy python3"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends $packages >/dev/null
echo "install-deps: $packages"
