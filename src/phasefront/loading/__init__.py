"""Loading: ram protocols (what the ram prescribes in time) and wall friction laws."""
