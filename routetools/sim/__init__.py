"""The animat simulator: worlds, locator, three-level automata, runs and experiments."""
