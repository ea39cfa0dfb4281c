"""A small text picture of the rotor numbering and spin directions, seen from above."""

from __future__ import annotations

import numpy as np

from ..vehicle import Vehicle

WIDTH = 29
HEIGHT = 11


def rotor_diagram(vehicle: Vehicle) -> str:
    """Rotors placed by their body position (x forward = up, y left = left).

    Each rotor shows its number and spin: ``(1 ccw)`` counter-clockwise seen from above.
    """
    grid = [[" "] * WIDTH for _ in range(HEIGHT)]
    cy, cx = HEIGHT // 2, WIDTH // 2
    pos = vehicle.rotor_positions_b
    reach = float(np.max(np.abs(pos[:, :2]))) or 1.0
    for i, (px, py, _) in enumerate(pos):
        row = cy - int(round(px / reach * (HEIGHT // 2 - 1)))
        col = cx - int(round(py / reach * (WIDTH // 2 - 4)))
        # arm from the centre to the rotor
        if col == cx:
            ch = "|"
        elif row == cy:
            ch = "-"
        else:
            ch = "\\" if (row - cy) * (col - cx) > 0 else "/"
        n = max(abs(row - cy), abs(col - cx))
        for k in range(1, n):
            r = cy + (row - cy) * k / n
            c = cx + (col - cx) * k / n
            rr = int(round(r))
            if rr != cy or row == cy:
                grid[rr][int(round(c))] = ch
        label = f"({i + 1} {'ccw' if vehicle.rotor_spin[i] > 0 else 'cw'})"
        start = max(0, min(WIDTH - len(label), col - len(label) // 2))
        for k, ch in enumerate(label):
            grid[row][start + k] = ch
    grid[cy][cx] = "+"
    lines = ["".join(r).rstrip() for r in grid]
    header = " " * (cx - 2) + "front (+x)"
    return "\n".join([header, *lines, " " * (cx - 8) + "left = +y, seen from above"])
