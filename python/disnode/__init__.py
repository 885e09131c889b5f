"""disnode: the NPSNET flight model, its trim and linear modes, and IEEE 1278.1 DIS Entity State
PDUs, from the disnode program's own C++ code (docs/library.md, section Python).

    import disnode
    run = disnode.fly("config/aircraft/a4.dat", duration=60.0, rate=60.0)
    run["vt"]          # airspeed, m/s: one element per aircraft per frame, as disnode fly's CSV

Bad input raises disnode.InputError (a ValueError) with the program's message; a failure while
running disnode.RunError (a RuntimeError).
"""
from disnode._disnode import *  # noqa: F401,F403
