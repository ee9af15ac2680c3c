"""Input and output: the MAVLink endpoints (UDP, TCP), the eeprom, mission and key files, the flight logs
(.tlog, truth log) and parameter files -- the SITL HAL's serial ports and storage."""
