"""The closed loops, one module per controller, listed in :mod:`rotorlab.control.registry`.

Each controller module holds one compiled block function ``update``; its gains (the
[controller] tables, their packing into the gain row) are a plain-Python module of
:mod:`rotorlab.control.gains`; ``design`` computes gains (LQR). Importing this package
imports no compiled code.
"""
