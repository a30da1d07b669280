"""Distilling the privileged reference into a student that sees only what the drone sees (DAgger)."""
