"""Running the control loop: the loop itself, rollouts and their metrics."""
