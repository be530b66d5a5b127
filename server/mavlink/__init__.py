"""The MAVLink gateway: every simulated glider as a MAVLink 2 vehicle on its own UDP port.

``MAVLINK20`` is set before pymavlink is first imported: without it pymavlink loads the
MAVLink 1 dialects (no extension fields, no signing). See docs/mavlink.md.
"""

import os

os.environ["MAVLINK20"] = "1"

from .gateway import Gateway

__all__ = ["Gateway"]
