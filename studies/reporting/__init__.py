"""The README's results, generated: every table between report markers comes from committed results."""
