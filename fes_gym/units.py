"""Unit conversions with names that say which way they go (multiply a value in the second unit by
the constant to get the first): ``cadence_rad_s = cadence_rpm * RAD_S_PER_RPM``."""

import math

RAD_PER_DEG = math.pi / 180.0
"""rad per degree: ``angle_rad = angle_deg * RAD_PER_DEG``."""
DEG_PER_RAD = 180.0 / math.pi
"""degrees per rad: ``angle_deg = angle_rad * DEG_PER_RAD``."""
RAD_S_PER_RPM = 2.0 * math.pi / 60.0
"""rad/s per revolution per minute: ``cadence_rad_s = cadence_rpm * RAD_S_PER_RPM``."""
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)
"""revolutions per minute per rad/s: ``cadence_rpm = cadence_rad_s * RPM_PER_RAD_S``."""
S_PER_US = 1e-6
"""seconds per microsecond (pulse widths)."""
A_PER_MA = 1e-3
"""amperes per milliampere (stimulation amplitudes)."""
