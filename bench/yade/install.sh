#!/bin/sh
# Install YADE 2023.02a (Debian 12 "bookworm" package `yade`) for the lmpdem-vs-YADE speed
# benchmark (bench/yade/run_bench.py).  lmpdem itself never needs YADE.
#   sh bench/yade/install.sh
set -eu
want=2023.02a
if command -v yade >/dev/null 2>&1 && yade --version 2>/dev/null | grep -q "$want"; then
    yade --version
    exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y yade
yade --version
# headless, one core:  yade -n -x -j1 script.py [args]   (-n no GUI, -x exit at the end,
# -j1 one OpenMP thread; the Debian build has OPENMP enabled)
