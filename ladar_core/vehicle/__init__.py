"""The vehicle: the non-linear quadrotor and its flight profiles 1-4."""
