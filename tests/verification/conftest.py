"""Shared builders for the verification scenes."""
