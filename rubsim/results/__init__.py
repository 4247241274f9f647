"""The results data layer: a run's records in the field's units and the signals derived from them.

:mod:`rubsim.results.records` reads the probes of a
:class:`~rubsim.simulation.results.SimulationResult` after the start-up transient (µm, µrad,
rpm, N); :mod:`rubsim.results.derived` computes spectra, orbits, order fits, RMS and contact
statistics from them, one way for the figures, the symptom table and the paper study.
"""
