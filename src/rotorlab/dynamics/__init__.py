"""The model family of rotorlab, compiled per block of vehicles.

:mod:`rotorlab.dynamics.registry` lists the models (and imports no compiled code); each
model module (body, hybrid, simplified, hover_linear, quaternion) holds its compiled
block functions; :mod:`rotorlab.dynamics.api` evaluates them for one vehicle from Python.
"""
