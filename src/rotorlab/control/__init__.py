"""The closed loops, one module per controller, listed in :mod:`rotorlab.control.registry`.

Each controller module holds one compiled block function ``update``; ``design`` computes
gains (LQR). Importing this package imports no compiled code.
"""
