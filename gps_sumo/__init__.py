"""gps-sumo: Guided Policy Search for urban driving in SUMO."""

__version__ = "0.1.0"
