#!/bin/bash
# The shear wave's viscous decay at 8, 16 and 32 particles per wavelength, against exp(-nu k^2 t)
# (about 80 s on one core): writes shear_decay.md and shear_decay.png; the runs go to out/.
set -euo pipefail
cd "$(dirname "$0")"
LMP="${1:-../../build/lmp}"
/usr/bin/python3 shear_decay.py --lmp "$LMP"
