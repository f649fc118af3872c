"""mathlib package."""
