"""driven."""
