"""Derived signals of a run — spectra, orbits, RMS, contact statistics — computed one way.

The figures (:mod:`rubsim.plots`), the symptom table (:mod:`rubsim.report.symptoms`) and the
paper study (:mod:`rubsim.study`) all take their numbers from here, so a line read off a
figure is the number in the table.

Spectra: every spectrum analyses the settled record (:func:`rubsim.results.records.settled`)
trimmed to :func:`spectrum_mask` — the longest leading part holding a whole number of
:data:`SPECTRUM_BLOCK_REVS` revolutions (whole revolutions when the record is shorter) — with
its mean removed (torsion: a straight line, as a free rigid-body twist may drift), a Hann
window and peak scaling (:func:`rubsim.signal.spectrum.amplitude_spectrum`). At constant speed
every shaft order from ⅓X up then falls on a bin and shows its true amplitude;
:func:`line_amplitudes` reads the lines off such a spectrum, and :func:`probe_lines` gives a
probe's lines that way (the numbers of its spectrum figure) — or, when the speed trend moves
the lines off their bins (a run-up or coast-down), by order tracking on the shaft angle.
"""

from rubsim.results.derived.motion import *
from rubsim.results.derived.spectra import *
