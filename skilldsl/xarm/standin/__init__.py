"""A local stand-in of the xArm controller, speaking the SDK's TCP protocol: a TEST DOUBLE for running the
real SDK and the driver without the arm (:class:`XArmStandIn`; ``python -m skilldsl.xarm.standin`` or
``skilldsl xarm-standin``). See :mod:`.server` for the threads and ports, :mod:`.protocol` for the wire
format, :mod:`.registers` for the commands it answers."""

from skilldsl.xarm.standin.server import XArmStandIn

__all__ = ["XArmStandIn"]
