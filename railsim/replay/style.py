"""Colours and scales of the replay, one place for the 3D view, the contact views and the plots.

One colour per wheelset everywhere (its axle and spin mark in 3D, its lines in every plot, its
contact view); the left wheel in the full colour and a wide line, the right wheel in a lighter
shade of it and a thinner line. Body colours are kept apart from the wheelset palette, so that a
pixel test can find the carbody and the bogie frames in a screenshot.
"""

from __future__ import annotations

import numpy as np

#: default arrow scales [m per N]: 1 m per 50 kN of normal force, 1 m per 20 kN of creep force
NORMAL_FORCE_SCALE = 1.0 / 50e3
CREEP_FORCE_SCALE = 1.0 / 20e3
#: contact view: patches drawn this many times their size (plan of the patch below the profiles)
CONTACT_PATCH_MAGNIFICATION = 5.0
#: contact view: normal force arrows [m of drawing per N] (0.4 mm per kN)
CONTACT_FORCE_SCALE = 0.4e-3 / 1e3

COL = {
    "rail": (150, 150, 160), "sleeper": (110, 85, 60), "centre_line": (200, 200, 200),
    "carbody": (40, 90, 210), "bogie": (235, 150, 20), "axlebox": (120, 120, 120), "other": (150, 120, 200),
    "wheel": (95, 95, 100), "point": (255, 230, 0), "normal": (220, 30, 30), "creep": (30, 190, 70),
    "patch": (255, 110, 0), "rail_2d": (110, 110, 120), "wheel_2d": (40, 40, 40),
}

#: wheelset colours, in order of the run's wheelsets (ws1 first); repeats after eight
WHEELSET_PALETTE = [(0, 114, 178), (0, 158, 115), (204, 121, 167), (213, 94, 0),
                    (86, 180, 233), (230, 159, 0), (120, 90, 160), (100, 100, 100)]

LINE_WIDTH = {"left": 2.0, "right": 1.2, "both": 1.6}


def wheelset_color(j: int) -> tuple[int, int, int]:
    """The colour of the ``j``-th wheelset of the run."""
    return WHEELSET_PALETTE[j % len(WHEELSET_PALETTE)]


def side_color(j: int, side: str) -> tuple[int, int, int]:
    """Wheelset ``j``'s colour for a wheel: full on the left, a lighter shade on the right."""
    c = np.array(wheelset_color(j), float)
    if side == "right":
        c = c + 0.45 * (255.0 - c)
    return tuple(int(round(v)) for v in c)


def color_key(names: list[str]) -> str:
    """A short text naming the wheelset colours (the plots' legends are off: they hide data)."""
    cn = ["blue", "green", "pink", "orange", "sky", "yellow", "violet", "grey"]
    return ", ".join(f"{w} {cn[j % len(cn)]}" for j, w in enumerate(names))
