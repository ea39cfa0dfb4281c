"""The bodies of the ``rotorlab`` commands; :mod:`rotorlab.cli` registers them on its typer app.

One module per command (``run`` also holds ``compare-models``); :mod:`.common` holds the
consoles, exit codes and the InputError guard they share. Importing these modules is
cheap: every library module a command needs is imported when the command runs.
"""
