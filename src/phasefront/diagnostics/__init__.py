"""Diagnostics: fronts, phase fractions and the energy budget."""
