"""Simulation: rollouts of a body driven by a CPG, their metrics, and scenes."""
