group: ADSB
description: >
  ADS-B receiver (ArduPilot AP_ADSB names, types and defaults, ADS-B in): the
  traffic a transceiver hears -- or ADSB_VEHICLE from any MAVLink link -- kept
  as a list of the nearest aircraft for AP_Avoidance (AVD_*).  ADSB_TYPE 0 (the
  default, as ArduCopter's) hears nothing.  In a swarm (xquad-sitl --count N)
  every vehicle's receiver hears the others' ADS-B out.  The ADS-B out
  settings (emitter type, size, squawk, RF) configure a transmitter that is not
  simulated and are not kept here.
params:
  ADSB_TYPE:
    {type: INT8, default: 0, min: 0, max: 4, unit: "",
     description: "0 = no ADS-B receiver (nothing heard); 1 uAvionix-MAVLink, 2 Sagetech, 3 uAvionix-UCP, 4 Sagetech MX: any of them hears the simulated traffic"}
  ADSB_LIST_MAX:
    {type: INT16, default: 25, min: 1, max: 100, unit: "",
     description: "aircraft kept, the nearest (a value outside 1..100 is set back to 25, as AP_ADSB's init)"}
  ADSB_LIST_RADIUS:
    {type: INT32, default: 2000, min: 0, max: 100000, unit: m,
     description: "aircraft farther than this are ignored (and dropped from the list); 0 = no limit"}
  ADSB_LIST_ALT:
    {type: INT16, default: 0, min: 0, max: 32767, unit: m,
     description: "aircraft more than this above or below are ignored; 0 = no limit"}
  ADSB_ICAO_ID:
    {type: INT32, default: 0, min: -1, max: 16777215, unit: "",
     description: "this aircraft's ICAO address: a report with it is ourself and ignored (0 or -1: none is known)"}
