"""Tasks: what a walker is asked to do (walk, fetch a ball, the reference protocol)."""
