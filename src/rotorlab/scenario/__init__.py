"""Scenario files: what to fly, validated into a frozen Scenario (SI inside).

:mod:`~rotorlab.scenario.schema` is the file's pydantic schema and its reference channels,
:mod:`~rotorlab.scenario.build` turns a file into a :class:`~rotorlab.scenario.build.Scenario`
(with the gain row of the controller's gains module, :mod:`rotorlab.control.gains`),
:mod:`~rotorlab.scenario.variants` applies per-run overrides. The references a scenario gives: command
:mod:`~rotorlab.scenario.signals`, position :mod:`~rotorlab.scenario.trajectory` kinds and
:mod:`~rotorlab.scenario.wind` fields. Nothing here flies.
"""
