"""Tools built on the simulation layer: evolution, actors, environments and the CLI."""
