"""Navigation: laser odometry, loop closure, the pose graph."""
