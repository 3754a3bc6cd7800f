"""Time stepping: the model contract, adaptive step control and the one driver loop."""
