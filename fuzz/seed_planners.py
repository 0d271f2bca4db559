"""Writes seed inputs for fuzz_planners into DIR: one ordinary request per family.

Layout (fuzz_planners.cpp): family byte, flags byte (1 v0, 2 vf, 4 a0+af, 8 duration,
16 vmax, 32 amax, 64 jmax, 128 vmin+amin), then little-endian doubles q0, qf and the
flagged values.
"""
import os
import struct
import sys

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
seeds = {
    "cubic_duration": (0, 8, [0.0, 1.0, 2.0]),
    "quintic_limits": (1, 16 | 32, [0.0, -2.5, 1.0, 4.0]),
    "septic_state": (2, 1 | 2 | 4 | 8, [0.0, 1.0, 0.1, -0.2, 0.5, 0.0, 3.0]),
    "trapezoid_limits": (3, 16 | 32, [0.0, 1.5, 1.0, 2.0]),
    "trapezoid_fitted": (3, 8 | 16 | 32, [0.0, 1.5, 3.0, 1.0, 2.0]),
    "scurve_limits": (4, 16 | 32 | 64, [0.0, 0.065, 0.8, 12.0, 80.0]),
    "scurve_fitted": (4, 8 | 16 | 32 | 64, [0.0, 3.0, 4.0, 1.5, 6.0, 60.0]),
    "scurve_asymmetric": (4, 1 | 2 | 4 | 16 | 32 | 64 | 128,
                          [0.0, 1.0, 0.5, -0.1, 0.3, 0.0, 1.0, 2.0, 10.0, -0.3, -0.5]),
}
for name, (family, flags, numbers) in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(bytes([family, flags]) + struct.pack("<%dd" % len(numbers), *numbers))
