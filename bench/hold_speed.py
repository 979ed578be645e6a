"""The holding analysis's cost per object (shapecli.checks.hold): three fingers under a
sphere, the six gravity loads and four pushes, with and without the least friction, and
the L1 epsilon. Run: ``python bench/hold_speed.py``."""

import math
import time

import numpy as np

from shapecli.checks.hold import Contacts, epsilon, gravity_loads, hold_loads, push_loads


def _sphere():
    azimuth = np.deg2rad([0.0, 120.0, 240.0])
    e = math.radians(15.0)
    points = np.stack(
        [math.cos(e) * np.cos(azimuth), math.cos(e) * np.sin(azimuth), -math.sin(e) * np.ones(3)], 1
    )
    return Contacts(points, -points, friction=0.5, max_force=2.0)


def _ms(call, repeat=50):
    call()
    start = time.perf_counter()
    for _ in range(repeat):
        call()
    return (time.perf_counter() - start) / repeat * 1e3


def main():
    contacts = _sphere()
    loads = {**gravity_loads(0.05), **push_loads()}
    quick = _ms(lambda: hold_loads(contacts, loads, friction=False))
    print(f"held + margin, 10 loads:            {quick:6.2f} ms")
    print(f"held + margin + friction, 10 loads: {_ms(lambda: hold_loads(contacts, loads)):6.2f} ms")
    print(f"epsilon (72 wrenches in 6-D):       {_ms(lambda: epsilon(contacts), 10):6.2f} ms")


if __name__ == "__main__":
    main()
