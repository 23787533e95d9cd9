"""Real-hand bridge: Mia serial protocol and driver, CAN bridge and client, safety layer,
simulated hand, and the fixed-rate loop.

Import the modules directly (``prosthesis_grasp.hardware.driver`` ...); this package imports
nothing heavy itself.
"""

from __future__ import annotations

__all__: list[str] = []
