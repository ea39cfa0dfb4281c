"""What a flight leaves behind: the Result, its files, plots, the replay page and videos.

:mod:`~rotorlab.output.result` holds a flight's data; :mod:`~rotorlab.output.io` writes and
reads result files, :mod:`~rotorlab.output.plots` and :mod:`~rotorlab.output.sweep_plots`
draw PNGs, :mod:`~rotorlab.output.animate` writes the self-contained replay page (assets in
``web/``) and :mod:`~rotorlab.output.export_video` its GIF/MP4. Nothing here flies: the
simulator produces Results, this package only formats them.
"""
