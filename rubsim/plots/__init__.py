"""Figures: every function draws data from rubsim.results on ``ax=`` and returns the Figure."""
