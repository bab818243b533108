"""scripted_keeper."""
