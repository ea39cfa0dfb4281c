"""The simulator: kernels generated per flight shape, packing, simulate and batches.

Only this package knows the kernel's array offsets and how a flight is laid out in
blocks of vehicles.
"""
