"""Where pictures of a task's scene are taken from, and the words drawn on them.

A :class:`Camera` looks at a target from an azimuth, an elevation and a distance. The
default for a task (:meth:`Camera.for_task`) frames the table and the robot together, seen
from in front of the robot and to its left (the robot's face, its arms and the objects
between them in view, none hidden behind the robot's back), at the distance that fits the
table, the robot's footprint and its head into the picture. ``project`` maps world points
to pixels, which is how object names (:func:`label`) and a status line (:func:`caption`)
are drawn onto a rendered image: PyBullet's software renderer draws no text itself.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

ROBOT_HEIGHT = 1.35  # m: the top of a PR2's head with the torso down, for framing


@dataclass(frozen=True)
class Camera:
    """A pinhole camera: ``target`` (m, world), ``azimuth`` and ``elevation`` of the eye about it (degrees; azimuth
    from the world's +x towards +y, elevation above the horizon), ``distance`` (m), vertical ``fov`` (degrees) and
    the picture's ``width`` × ``height`` (pixels)."""

    target: tuple[float, float, float] = (0.0, 0.0, 0.7)
    azimuth: float = 135.0
    elevation: float = 30.0
    distance: float = 2.5
    fov: float = 45.0
    width: int = 800
    height: int = 600

    @property
    def eye(self) -> np.ndarray:
        """The camera's position in the world (m)."""
        a, e = np.radians(self.azimuth), np.radians(self.elevation)
        return np.asarray(self.target) + self.distance * np.array(
            [np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)]
        )

    def view_matrix(self) -> np.ndarray:
        """The 4×4 world-to-camera matrix (OpenGL convention: the camera looks along its −z, +y up)."""
        eye, target = self.eye, np.asarray(self.target, dtype=float)
        f = target - eye
        f /= np.linalg.norm(f)
        s = np.cross(f, [0.0, 0.0, 1.0])
        s /= np.linalg.norm(s)
        u = np.cross(s, f)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = s, u, -f
        m[:3, 3] = -m[:3, :3] @ eye
        return m

    def projection_matrix(self, near: float = 0.05, far: float = 20.0) -> np.ndarray:
        """The 4×4 OpenGL perspective matrix of this camera's field of view and aspect."""
        f = 1.0 / np.tan(np.radians(self.fov) / 2)
        aspect = self.width / self.height
        return np.array(
            [
                [f / aspect, 0, 0, 0],
                [0, f, 0, 0],
                [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
                [0, 0, -1, 0],
            ]
        )

    def project(self, points) -> np.ndarray:
        """Pixel coordinates ``(N, 2)`` (x right, y down) of world ``points`` ``(N, 3)``; NaN behind the camera."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        h = np.c_[pts, np.ones(len(pts))] @ (self.projection_matrix() @ self.view_matrix()).T
        w = h[:, 3:4]
        ndc = np.where(w > 1e-9, h[:, :2] / np.where(w > 1e-9, w, 1.0), np.nan)
        return np.c_[(ndc[:, 0] + 1) / 2 * self.width, (1 - ndc[:, 1]) / 2 * self.height]

    def ray_point(self, x: float, y: float, depth: float) -> np.ndarray:
        """The world point seen at pixel ``(x, y)`` ``depth`` metres in front of the camera (along its axis)."""
        t = np.tan(np.radians(self.fov) / 2)
        d = np.array([(2 * x / self.width - 1) * t * self.width / self.height, (1 - 2 * y / self.height) * t, -1.0])
        v = self.view_matrix()
        return v[:3, :3].T @ (d * depth - v[:3, 3])

    def with_(self, **changes) -> Camera:
        """This camera with ``changes`` (any field; None values are ignored)."""
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    @classmethod
    def for_task(
        cls,
        task,
        width: int = 800,
        height: int = 600,
        margin: float = 0.06,
        robot_points=None,
        fov: float = 45.0,
        top: float | None = None,
    ) -> Camera:
        """The camera that frames ``task``'s table and robot, from the robot's front left (see the module);
        ``robot_points`` (world xyz, e.g. the corners of its links' bounding boxes) replace the robot's footprint
        and head height as what must be in the picture (an empty list: there is no robot); ``top`` leaves room for
        a caption."""
        cx, cy = task.table["center"]
        tx, ty, th = task.table["size"]
        base = list(task.robot.get("base", [0.0, 0.0, 0.0])) + [0.0] * 3
        bx, by, heading = float(base[0]), float(base[1]), float(base[2])
        corners = [(cx + sx * tx / 2, cy + sy * ty / 2, th) for sx in (-1, 1) for sy in (-1, 1)]
        robot = [(bx + sx * 0.33, by + sy * 0.33, z) for sx in (-1, 1) for sy in (-1, 1) for z in (0.0, ROBOT_HEIGHT)]
        if robot_points is not None:  # what the robot's links cover (none: a scene without a robot)
            robot = [(float(q[0]), float(q[1]), float(q[2])) for q in np.asarray(robot_points).reshape(-1, 3)]
        pts = np.array(corners + robot)
        target = (pts.min(axis=0) + pts.max(axis=0)) / 2
        target[2] = th * 0.85
        cam = cls(
            target=(float(target[0]), float(target[1]), float(target[2])),
            azimuth=float(np.degrees(heading)) + 50.0,
            elevation=28.0,
            fov=fov,
            width=width,
            height=height,
        )
        return cam.fitted(pts, margin, top)

    def fitted(self, points, margin: float = 0.06, top: float | None = None) -> Camera:
        """This camera moved along its line of sight to the nearest distance at which every one of ``points`` is in
        the picture with ``margin`` (fraction of the picture) to spare, ``top`` (default ``margin``) at the top."""
        top = margin if top is None else top
        pts = np.asarray(points, dtype=float)
        lo, hi = 0.3, 50.0
        for _ in range(40):
            mid = (lo + hi) / 2
            px = self.with_(distance=mid).project(pts)
            inside = (
                np.all(np.isfinite(px))
                and px[:, 0].min() >= margin * self.width
                and px[:, 0].max() <= (1 - margin) * self.width
                and px[:, 1].min() >= top * self.height
                and px[:, 1].max() <= (1 - margin) * self.height
            )
            lo, hi = (lo, mid) if inside else (mid, hi)
        return self.with_(distance=hi)


def _font(size: int):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1: one bitmap size
        return ImageFont.load_default()


def place_tags(anchors, sizes, width: int, height: int) -> list[tuple[float, float, float, float] | None]:
    """A box ``(left, top, right, bottom)`` in the picture for each tag of ``sizes`` ``(w, h)`` near its pixel
    ``anchors``, none covering another: tried above, below, beside and diagonally, further out each round; None
    where no free place is near (or the anchor is outside the picture). Tags nearer the top are placed first."""
    anchors = np.asarray(anchors, dtype=float).reshape(-1, 2)
    boxes: list[tuple[float, float, float, float] | None] = [None] * len(anchors)
    placed: list[tuple[float, float, float, float]] = []
    for i in np.argsort(np.where(np.isfinite(anchors[:, 1]), anchors[:, 1], np.inf)):
        x, y = anchors[i]
        w, h = sizes[i]
        if not (np.isfinite(x) and np.isfinite(y) and 0 <= x < width and 0 <= y < height):
            continue
        for k in range(1, 8):
            for dx, dy in ((0, -1), (0, 1), (1, 0), (-1, 0), (1, -1), (-1, -1), (1, 1), (-1, 1)):
                left = float(np.clip(x + dx * (k * 0.6 * h + (w / 2 if dx else 0)) - w / 2, 0, max(width - w, 0)))
                top = float(np.clip(y + dy * k * 1.3 * h - h / 2, 0, max(height - h, 0)))
                box = (left, top, left + w, top + h)
                if not any(box[0] < q[2] and q[0] < box[2] and box[1] < q[3] and q[1] < box[3] for q in placed):
                    boxes[i] = box
                    break
            if boxes[i] is not None:
                break
        if boxes[i] is not None:
            placed.append(boxes[i])
    return boxes


def label(image: np.ndarray, camera: Camera, points: dict[str, np.ndarray], size: int | None = None) -> np.ndarray:
    """``image`` with each name of ``points`` (world xyz) written beside where ``camera`` sees it, on a dark tag with a
    leader line (:func:`place_tags`: no tag covers another; one with no free place near is left out)."""
    from PIL import Image, ImageDraw

    if not points:
        return image
    size = size or max(10, camera.height // 45)
    img = Image.fromarray(image).convert("RGBA")
    layer = Image.new("RGBA", img.size, (0, 0, 0, 0))
    draw = ImageDraw.Draw(layer)
    font = _font(size)
    names = list(points)
    px = camera.project(np.array([points[n] for n in names]))
    bbox = [draw.textbbox((0, 0), n, font=font) for n in names]
    boxes = place_tags(px, [(r - l + 8, b - t + 6) for l, t, r, b in bbox], camera.width, camera.height)
    for (x, y), box, name, (l, t, _, _) in zip(px, boxes, names, bbox):
        if box is None:
            continue
        anchor = (min(max(x, box[0]), box[2]), min(max(y, box[1]), box[3]))
        draw.line([(x, y), anchor], fill=(20, 20, 20, 220), width=1)
        draw.ellipse([x - 2, y - 2, x + 2, y + 2], fill=(20, 20, 20, 230))
        draw.rectangle(box, fill=(25, 25, 30, 190))
        draw.text((box[0] + 4 - l, box[1] + 3 - t), name, font=font, fill=(255, 255, 255, 255))
    return np.asarray(Image.alpha_composite(img, layer).convert("RGB"))


def caption(image: np.ndarray, lines: list[str], size: int | None = None) -> np.ndarray:
    """``image`` with ``lines`` of text on a dark band along its top (a run's time and active node)."""
    from PIL import Image, ImageDraw

    if not lines:
        return image
    h = image.shape[0]
    size = size or max(10, h // 36)
    img = Image.fromarray(image).convert("RGBA")
    layer = Image.new("RGBA", img.size, (0, 0, 0, 0))
    draw = ImageDraw.Draw(layer)
    font = _font(size)
    band = int(len(lines) * size * 1.35 + 8)
    draw.rectangle([0, 0, img.size[0], band], fill=(15, 15, 20, 170))
    for k, text in enumerate(lines):
        draw.text((8, 4 + k * size * 1.35), text, font=font, fill=(255, 255, 255, 255))
    return np.asarray(Image.alpha_composite(img, layer).convert("RGB"))


__all__ = ["Camera", "caption", "label", "place_tags"]
