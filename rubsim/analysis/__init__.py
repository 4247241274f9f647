"""Linear analyses of a rig: static state, modes, Campbell diagram, unbalance response."""
