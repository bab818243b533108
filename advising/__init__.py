"""advising."""
