"""The UFACTORY xArm through its SDK: the driver (:mod:`.driver`, a :class:`skilldsl.robot.Robot`), its
clock (:mod:`.clock`), the arm's own limits (:mod:`.limits`), the robot kind ``--robot xarm`` and its dry
run (:mod:`.connect`), and a local stand-in of the controller for tests without the arm (:mod:`.standin`).

Nothing is imported here, so that ``skilldsl run --help`` stays cheap; the SDK is the extra
``skilldsl[xarm]``, imported only by :mod:`.sdk`.
"""
