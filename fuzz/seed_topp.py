"""Writes seed inputs for fuzz_topp into DIR: a few ordinary via-point paths.

Layout (fuzz_topp.cpp): joints byte (1 + b % 3), points byte (2 + b % 5); per point the time
to the next one and its joint positions (little-endian doubles); per joint vmax and amax;
then the grid byte (2 + b % 299) and the discretization byte (odd: collocation).
"""
import os
import struct
import sys

out = sys.argv[1]
os.makedirs(out, exist_ok=True)


def case(joints, points, limits, grid, scheme):
    b = bytes([joints - 1, len(points) - 2])
    for dt, q in points:
        b += struct.pack("<%dd" % (1 + len(q)), dt, *q)
    for vmax, amax in limits:
        b += struct.pack("<2d", vmax, amax)
    return b + bytes([grid - 2, scheme])


seeds = {
    "one_joint": case(1, [(1.0, [0.0]), (1.0, [0.75]), (0.0, [1.5])], [(1.0, 2.0)], 200, 0),
    "two_joints_collocation": case(2, [(0.5, [0.0, 0.0]), (0.7, [0.5, -0.2]), (0.0, [1.0, 0.3])],
                                   [(1.0, 4.0), (0.8, 3.0)], 150, 1),
    "three_joints_repeated": case(3, [(1.0, [0.0, 0.1, 0.2]), (1.0, [0.0, 0.1, 0.2]), (1.0, [0.4, 0.0, 0.2]),
                                      (0.0, [0.8, -0.3, 0.5])], [(1.0, 4.0), (1.0, 4.0), (2.0, 1.0)], 100, 0),
}
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
