"""Plots and renders of phasefront results; matplotlib and pyvista load only when used."""
