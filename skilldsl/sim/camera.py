"""The eye-in-hand RGB-D camera: a pinhole model rendered by PyBullet's TinyRenderer.

Conventions
-----------
The camera frame follows OpenCV: x right, y down, z forward along the optical axis. OpenGL (which PyBullet's
view and projection matrices use) looks along -z with y up, so the OpenGL eye frame is the OpenCV frame
turned by pi about x. Pixel (u, v) = (0, 0) is the *centre* of the top-left pixel (OpenCV). An ideal
rasteriser sampling pixel centres would put the principal point at ((W - 1) / 2, (H - 1) / 2); TinyRenderer
samples at integer viewport coordinates and flips rows, which moves the image by (+0.5, -0.5) px. This offset
(:data:`TINY_RENDERER_PIXEL_OFFSET`) was measured by rendering squares at random known positions and
comparing mask centroids with their projections (tests/perception/test_camera.py keeps it checked), and it
is part of the intrinsics the camera reports: ignoring it biases marker positions by about 1 mm per metre.

``fov_deg`` is the vertical field of view (PyBullet's convention); pixels are square, so
fx = fy = (H / 2) / tan(fov / 2). The default 42 deg is the vertical field of view of the Intel RealSense D435
colour camera the study mounts on the xArm wrist.

Depth is metric z-depth along the optical axis (not the distance along the ray), linearised from the
non-linear OpenGL z-buffer: z = f n / (f - (f - n) d). Pixels that see nothing read ``far``.
"""

from __future__ import annotations

import contextlib

import numpy as np
import pybullet as p

from skilldsl.geometry import Pose
from skilldsl.robot.base import CameraFrame
from skilldsl.sim.culling import FrustumCulling, frustum_tangents
from skilldsl.sim.markers import MarkerHandle, sync_markers

#: OpenCV camera frame -> OpenGL eye frame (flip y and z).
_CV_TO_GL = np.diag([1.0, -1.0, -1.0, 1.0])

#: Camera frame in the TCP frame: 8 cm beside the gripper axis along TCP x (across the fingers' closing
#: direction, so the fingers do not block the view) and 15 cm behind the TCP (1 cm in front of the xArm
#: flange), looking along the TCP z axis tilted 10 deg towards that axis. Checked on
#: ``xarm6_with_gripper.urdf`` at the home pose: the finger tips only touch the image's left border.
DEFAULT_HAND_EYE = Pose([0.08, 0.0, -0.15]).rotated([0.0, 1.0, 0.0], np.radians(-10.0))


#: Shift [px] of TinyRenderer's image relative to an ideal pixel-centre-sampling pinhole camera.
TINY_RENDERER_PIXEL_OFFSET = (0.5, -0.5)


def intrinsics_from_fov(width: int, height: int, fov_deg: float,
                        pixel_offset: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """3x3 pinhole matrix K of a ``width`` x ``height`` image with vertical field of view ``fov_deg``.

    ``pixel_offset`` shifts the principal point from the ideal ((W - 1) / 2, (H - 1) / 2).
    """
    f = (height / 2.0) / np.tan(np.radians(fov_deg) / 2.0)
    cx = (width - 1) / 2.0 + pixel_offset[0]
    cy = (height - 1) / 2.0 + pixel_offset[1]
    return np.array([[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]])


def linearize_depth(zbuffer: np.ndarray, near: float, far: float) -> np.ndarray:
    """Metric z-depth [m] from PyBullet's z-buffer values in [0, 1]."""
    zbuffer = np.asarray(zbuffer, dtype=np.float64)
    return far * near / (far - (far - near) * zbuffer)


def view_matrix(camera_pose: Pose) -> np.ndarray:
    """4x4 OpenGL view matrix (world -> eye) of a camera whose OpenCV frame is ``camera_pose`` in the world."""
    return np.linalg.inv(camera_pose.as_matrix() @ _CV_TO_GL)


def projection_matrix(width: int, height: int, fov_deg: float, near: float, far: float) -> np.ndarray:
    """4x4 OpenGL perspective projection of the pinhole model (same as ``computeProjectionMatrixFOV``)."""
    t = 1.0 / np.tan(np.radians(fov_deg) / 2.0)
    aspect = width / height
    return np.array([
        [t / aspect, 0.0, 0.0, 0.0],
        [0.0, t, 0.0, 0.0],
        [0.0, 0.0, (far + near) / (near - far), 2.0 * far * near / (near - far)],
        [0.0, 0.0, -1.0, 0.0],
    ])


def project_points(points_camera: np.ndarray, intrinsics: np.ndarray) -> np.ndarray:
    """Pixel coordinates (N, 2) of points (N, 3) given in the OpenCV camera frame [m]."""
    points = np.atleast_2d(points_camera)
    uvw = points @ np.asarray(intrinsics).T
    return uvw[:, :2] / uvw[:, 2:3]


class WristCamera:
    """An RGB-D camera fixed to the TCP through the hand-eye transform ``hand_eye`` (camera in TCP frame).

    Parameters
    ----------
    client : PyBullet physics client id.
    width, height : image size [px]; 640x480 by default, 320x240 is about 4x cheaper (see benchmarks/).
    fov_deg : vertical field of view [deg].
    near, far : clipping planes [m]; depth is clipped to this range.
    hand_eye : camera frame (OpenCV convention) in the TCP frame.
    base_pose : the robot base frame in the world (TCP and camera poses are in the base frame).
    markers : attached tags to move onto their parents before each image (see :func:`sync_markers`).
    light_direction : direction towards the light in the world frame (TinyRenderer's single light).
    rgb_noise_std : standard deviation of Gaussian pixel noise [intensity levels, 0..255]; 0 = none.
    depth_noise_std_m : standard deviation of Gaussian depth noise [m] (a D435 at 0.4 m: about 1 mm).
    seed : seed of the noise generator (the image sequence is deterministic per seed).
    culled_bodies : bodies whose links out of view are left out of the render (the arm carrying the camera;
        the image is the same, see :mod:`skilldsl.sim.culling`).
    """

    def __init__(self, client: int, width: int = 640, height: int = 480, fov_deg: float = 42.0,
                 near: float = 0.02, far: float = 3.0, hand_eye: Pose = DEFAULT_HAND_EYE,
                 base_pose: Pose | None = None,
                 markers: list[MarkerHandle] | None = None,
                 light_direction: tuple[float, float, float] = (0.3, 0.2, 1.0), rgb_noise_std: float = 0.0,
                 depth_noise_std_m: float = 0.0, seed: int = 0, culled_bodies: list[int] | None = None) -> None:
        if width <= 0 or height <= 0:
            raise ValueError(f"image size must be positive, got {width}x{height}")
        if not 0.0 < near < far:
            raise ValueError(f"need 0 < near < far, got near={near}, far={far}")
        if not 0.0 < fov_deg < 180.0:
            raise ValueError(f"fov_deg must be in (0, 180), got {fov_deg}")
        self.client = client
        self.width, self.height = int(width), int(height)
        self.fov_deg, self.near, self.far = float(fov_deg), float(near), float(far)
        self.hand_eye = hand_eye
        self.base_pose = base_pose if base_pose is not None else Pose(np.zeros(3))
        self.markers: list[MarkerHandle] = list(markers or [])
        self.light_direction = list(light_direction)
        if rgb_noise_std < 0 or depth_noise_std_m < 0:
            raise ValueError("noise standard deviations must be >= 0")
        self.rgb_noise_std, self.depth_noise_std_m = float(rgb_noise_std), float(depth_noise_std_m)
        self._rng = np.random.default_rng(seed)
        self._projection = projection_matrix(self.width, self.height, self.fov_deg, self.near, self.far)
        self._occlusions: list[tuple[float, float]] = []
        self._culling = FrustumCulling(client, list(culled_bodies)) if culled_bodies else None
        self._tangents = frustum_tangents(self.intrinsics, self.width, self.height)

    def occlude(self, start: float, end: float) -> None:
        """Cover the lens from ``start`` to ``end`` (times [s] as given to :meth:`capture`): the images taken
        then are black and read ``near`` everywhere, like a hand held in front of the camera."""
        if end < start:
            raise ValueError(f"an occlusion must end after it starts, got {start} .. {end}")
        self._occlusions.append((float(start), float(end)))

    def occluded(self, time: float) -> bool:
        return any(start <= time < end for start, end in self._occlusions)

    @property
    def intrinsics(self) -> np.ndarray:
        """3x3 pinhole matrix K [px]."""
        return intrinsics_from_fov(self.width, self.height, self.fov_deg, TINY_RENDERER_PIXEL_OFFSET)

    def camera_pose(self, tcp_pose: Pose) -> Pose:
        """Camera frame in the base frame for a TCP at ``tcp_pose``."""
        return tcp_pose * self.hand_eye

    def capture(self, tcp_pose: Pose, time: float = 0.0) -> CameraFrame:
        """Render an RGB-D image from the camera carried by a TCP at ``tcp_pose`` (base frame) at ``time`` [s].

        The frame's ``camera_pose`` is ``tcp_pose * hand_eye``, in the base frame.
        """
        return self.capture_frames(tcp_pose, 1, time)[0]

    def capture_frames(self, tcp_pose: Pose, count: int, time: float = 0.0) -> list[CameraFrame]:
        """``count`` images taken at one instant from a TCP at ``tcp_pose``: the scene is rendered once (the
        renderer is deterministic, so a second render of the same instant is the same image) and each frame
        gets its own sensor noise, exactly as ``count`` calls of :meth:`capture` would give."""
        camera_pose = self.camera_pose(tcp_pose)
        if self.occluded(time):
            rgb, depth = np.zeros((self.height, self.width, 3), np.uint8), np.full((self.height, self.width), self.near)
        else:
            rgb, depth = self._render_clean(camera_pose)
        return [self._frame(rgb, depth, camera_pose, time) for _ in range(count)]

    def render(self, camera_pose: Pose, time: float = 0.0) -> CameraFrame:
        """Render an RGB-D image from a camera at ``camera_pose`` (OpenCV frame in the base frame)."""
        rgb, depth = self._render_clean(camera_pose)
        return self._frame(rgb, depth, camera_pose, time)

    def _render_clean(self, camera_pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        sync_markers(self.markers)
        in_world = self.base_pose * camera_pose
        culled = (self._culling.out_of_view_hidden(in_world, self._tangents, self.near, self.far)
                  if self._culling is not None else contextlib.nullcontext())
        with culled:
            _, _, rgba, zbuffer, _ = p.getCameraImage(
                self.width, self.height, viewMatrix=view_matrix(in_world).flatten(order="F").tolist(),
                projectionMatrix=self._projection.flatten(order="F").tolist(),
                renderer=p.ER_TINY_RENDERER, shadow=0, lightDirection=self.light_direction,
                flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=self.client)
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3]
        depth = linearize_depth(np.asarray(zbuffer).reshape(self.height, self.width), self.near, self.far)
        return rgb, depth

    def _frame(self, rgb: np.ndarray, depth: np.ndarray, camera_pose: Pose, time: float) -> CameraFrame:
        rgb, depth = self._add_noise(rgb, depth)
        return CameraFrame(rgb=np.ascontiguousarray(rgb), depth=np.clip(depth, self.near, self.far),
                           intrinsics=self.intrinsics, camera_pose=camera_pose, time=time)

    def _add_noise(self, rgb: np.ndarray, depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # in place on the fresh noise arrays: the same float32 / float64 arithmetic without five temporaries
        if self.rgb_noise_std > 0:
            noisy = self._rng.standard_normal(rgb.shape, dtype=np.float32)
            noisy *= self.rgb_noise_std
            noisy += rgb
            rgb = np.clip(np.rint(noisy, out=noisy), 0, 255, out=noisy).astype(np.uint8)
        if self.depth_noise_std_m > 0:
            noise = self._rng.standard_normal(depth.shape)
            noise *= self.depth_noise_std_m
            depth = np.add(depth, noise, out=noise)
        return rgb, depth


class FixedCamera:
    """A camera standing in the cell at ``eye`` [m] looking at ``target`` (world frame, z up): RGB images
    (H, W, 3) of ``world`` with TinyRenderer, for videos of a run (not a sensor of the robot)."""

    def __init__(self, world, size: tuple[int, int], eye, target, fov_deg: float = 45.0) -> None:
        self.world = world
        self.width, self.height = size
        self._view = p.computeViewMatrix(list(eye), list(target), [0.0, 0.0, 1.0])
        self._projection = p.computeProjectionMatrixFOV(fov_deg, self.width / self.height, 0.05, 6.0)

    def render(self) -> np.ndarray:
        _, _, rgba, _, _ = p.getCameraImage(
            self.width, self.height, viewMatrix=self._view, projectionMatrix=self._projection,
            renderer=p.ER_TINY_RENDERER, shadow=0, lightDirection=[0.4, -0.3, 1.0],
            flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=self.world.client)
        return np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3]
