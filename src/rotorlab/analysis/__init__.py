"""What is computed from flights: metrics, closed-loop poles, model comparison, sweeps, tuning.

:mod:`~rotorlab.analysis.metrics` (step response, tilt), :mod:`~rotorlab.analysis.closed_loop`
(poles of plant + controller at hover), :mod:`~rotorlab.analysis.compare` (every model on
one scenario), :mod:`~rotorlab.analysis.sweep` and :mod:`~rotorlab.analysis.sweep_run`
(parameter sweeps), :mod:`~rotorlab.analysis.tune` (gain search on
:mod:`~rotorlab.analysis.itae`, :mod:`~rotorlab.analysis.step_info` and
:mod:`~rotorlab.analysis.tune_parameters`). The open-loop linearisation is
:mod:`rotorlab.linearize`, below the controllers (the LQR design uses it).
"""
