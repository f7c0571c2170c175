"""A local stand-in of the xArm controller, speaking the SDK's TCP protocol: a TEST DOUBLE for running the
real SDK and the driver without the arm (:class:`XArmStandIn`; ``python -m skilldsl.xarm.standin`` or
``skilldsl xarm-standin``). See :mod:`.server` for the threads and ports, :mod:`.protocol` for the wire
format, :mod:`.registers` for the commands it answers. Submodules load on first use (``skilldsl --help``
reads :mod:`.command`'s options without numpy)."""

__all__ = ["XArmStandIn"]


def __getattr__(name: str):
    if name == "XArmStandIn":
        from skilldsl.xarm.standin.server import XArmStandIn

        return XArmStandIn
    raise AttributeError(f"module 'skilldsl.xarm.standin' has no attribute {name!r}")
