"""Figures and metrics of a recorded run, as in the paper's Figs. 9-12 and 14-17.

* :mod:`.extract`: a bag -> time series (:class:`RunSeries`), topics matched by suffix;
* :mod:`.figures`: the four figures (matplotlib, Agg);
* :mod:`.cli`: ``ros2 run robcutt_bringup report BAG [--out DIR]``.
"""
