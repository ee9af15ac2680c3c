"""STATUSTEXT severities (MAV_SEVERITY), the one place the firmware's texts take them from."""

from __future__ import annotations

from enum import IntEnum


class Severity(IntEnum):
    EMERGENCY = 0
    ALERT = 1
    CRITICAL = 2
    ERROR = 3
    WARNING = 4
    NOTICE = 5
    INFO = 6
    DEBUG = 7


SEV_EMERGENCY, SEV_ALERT, SEV_CRITICAL, SEV_ERROR = Severity.EMERGENCY, Severity.ALERT, Severity.CRITICAL, Severity.ERROR
SEV_WARNING, SEV_NOTICE, SEV_INFO, SEV_DEBUG = Severity.WARNING, Severity.NOTICE, Severity.INFO, Severity.DEBUG
