"""The simulator: kernels generated per flight shape, packing, simulate and batches.

This package lays a flight out in blocks of vehicles and runs it; the array offsets it
packs by are rotorlab.layout's, shared with the compiled models and controllers (and
with the vehicle's parameter row and the controllers' gains modules), never held by a
Vehicle or a Scenario.
"""
