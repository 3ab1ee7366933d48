"""Sensory feedback and reflexes: stages of the control loop between the senses and the motor command."""
