"""Simulation: scenes (2D and 3D), sensor models, ray casting, trajectories, the simulator."""
