"""Top-down ``rgb_array`` frames of a co-simulation, without sumo-gui or a display.

The static layer (grass, every lane of the net with its borders, junction areas and the ego's
reference path) is rasterised once per scenario with Pillow at ``scale`` px/m; a frame crops a
``size``-pixel window centred on the ego's centre (north up: +y is up, +x right) and draws the
vehicles on it as filled oriented boxes: the ego in :data:`EGO_RGB`, the obstacle in
:data:`OBSTACLE_RGB`, a blocker in :data:`BLOCKER_RGB`, other traffic in :data:`TRAFFIC_RGB`.
Pillow polygons are not anti-aliased, so every vehicle pixel has exactly its colour (the tests
rely on it).

Pixel ``(row, col)`` of world point ``(x, y)``: ``col = (x - x0) * scale``, ``row = (y1 - y) *
scale`` with ``(x0, y1)`` the window's top-left corner (:meth:`TopDownRenderer.world_to_pixel`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from gps_sumo.scenario.reference import load_net

FRAME_SIZE = (480, 480)  # px (width, height) of a frame
FRAME_VIEW = 60.0  # m shown across the frame's width
GRASS_RGB = (92, 122, 78)
ROAD_RGB = (72, 72, 72)
BORDER_RGB = (190, 190, 190)
PATH_RGB = (250, 210, 60)
EGO_RGB = (220, 30, 30)
OBSTACLE_RGB = (30, 90, 220)
BLOCKER_RGB = (240, 160, 20)  # the scripted blocker of an overtaking task
TRAFFIC_RGB = (235, 235, 235)
MARGIN = 80.0  # m of grass around the net's bounding box (the window never leaves the image)


@dataclass(frozen=True)
class Box:
    """A vehicle to draw: centre ``(cx, cy)`` (m), ``heading`` (rad CCW from east), size (m)."""

    cx: float
    cy: float
    heading: float
    length: float
    width: float


def box_corners(box: Box) -> np.ndarray:
    """The world corners ``(4, 2)`` of ``box``: front-left, front-right, rear-right, rear-left."""
    c, s = math.cos(box.heading), math.sin(box.heading)
    hl, hw = 0.5 * box.length, 0.5 * box.width
    local = np.array([[hl, hw], [hl, -hw], [-hl, -hw], [-hl, hw]])
    return np.array([box.cx, box.cy]) + local @ np.array([[c, s], [-s, c]])


def _lane_polygon(shape: np.ndarray, width: float) -> np.ndarray:
    """The outline ``(2K, 2)`` of a lane of centreline ``shape (K, 2)`` and ``width``: the left
    border forward, then the right border backward (vertex normals averaged)."""
    seg = np.diff(shape, axis=0)
    seg /= np.maximum(np.hypot(seg[:, 0], seg[:, 1]), 1e-9)[:, None]
    tangent = np.vstack([seg[:1], seg[:-1] + seg[1:], seg[-1:]])
    tangent /= np.maximum(np.hypot(tangent[:, 0], tangent[:, 1]), 1e-9)[:, None]
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1) * (0.5 * width)
    return np.vstack([shape + normal, (shape - normal)[::-1]])


class TopDownRenderer:
    """Frames of one scenario's net: ``frame(ego, traffic)`` -> ``(H, W, 3) uint8``."""

    def __init__(self, net_file: Path, path_points: np.ndarray,
                 size: tuple[int, int] = FRAME_SIZE, view: float = FRAME_VIEW) -> None:
        self.size = (int(size[0]), int(size[1]))
        self.scale = self.size[0] / float(view)  # px per m
        net = load_net(net_file)
        (bx0, by0), (bx1, by1) = net.getBBoxXY()
        self._x0, self._y1 = bx0 - MARGIN, by1 + MARGIN
        width = math.ceil((bx1 - bx0 + 2 * MARGIN) * self.scale)
        height = math.ceil((by1 - by0 + 2 * MARGIN) * self.scale)
        image = Image.new("RGB", (width, height), GRASS_RGB)
        draw = ImageDraw.Draw(image)
        for node in net.getNodes():
            shape = node.getShape()
            if len(shape) >= 3:
                draw.polygon(self._to_image(np.asarray(shape, dtype=float)), fill=ROAD_RGB)
        lanes = [(np.asarray(lane.getShape(), dtype=float), lane.getWidth(),
                  edge.getFunction() == "internal")
                 for edge in net.getEdges(withInternal=True) for lane in edge.getLanes()]
        for shape, lane_width, _ in lanes:
            if len(shape) >= 2:
                draw.polygon(self._to_image(_lane_polygon(shape, lane_width)), fill=ROAD_RGB)
        for shape, lane_width, internal in lanes:  # borders on top of every fill
            if len(shape) >= 2 and not internal:
                outline = self._to_image(_lane_polygon(shape, lane_width))
                draw.line([*outline, outline[0]], fill=BORDER_RGB, width=1)
        draw.line(self._to_image(np.asarray(path_points, dtype=float)), fill=PATH_RGB,
                  width=max(1, round(0.3 * self.scale)))
        self._background = image

    def _to_image(self, points: np.ndarray) -> list[tuple[float, float]]:
        """World points ``(K, 2)`` -> background-image pixel coordinates (x right, y down)."""
        cols = (points[:, 0] - self._x0) * self.scale
        rows = (self._y1 - points[:, 1]) * self.scale
        return list(zip(cols.tolist(), rows.tolist(), strict=True))

    def window(self, cx: float, cy: float) -> tuple[float, float]:
        """Top-left world corner ``(x0, y1)`` of the frame centred on ``(cx, cy)``."""
        w, h = self.size
        col0 = round((cx - self._x0) * self.scale - 0.5 * w)
        row0 = round((self._y1 - cy) * self.scale - 0.5 * h)
        return self._x0 + col0 / self.scale, self._y1 - row0 / self.scale

    def world_to_pixel(self, x: float | np.ndarray, y: float | np.ndarray,
                       centre: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
        """``(row, col)`` (float pixels) of world points in the frame centred on ``centre``."""
        x0, y1 = self.window(*centre)
        return (y1 - np.asarray(y)) * self.scale, (np.asarray(x) - x0) * self.scale

    def frame(self, ego: Box, traffic: Sequence[tuple[Box, tuple[int, int, int]]] = ()
              ) -> np.ndarray:
        """The ``(H, W, 3) uint8`` frame centred on the ego: static layer, ``traffic`` boxes in
        their colours, the ego on top."""
        x0, y1 = self.window(ego.cx, ego.cy)
        col0 = round((x0 - self._x0) * self.scale)
        row0 = round((self._y1 - y1) * self.scale)
        w, h = self.size
        image = self._background.crop((col0, row0, col0 + w, row0 + h))
        draw = ImageDraw.Draw(image)
        for box, rgb in [*traffic, (ego, EGO_RGB)]:
            corners = box_corners(box)
            cols = (corners[:, 0] - x0) * self.scale
            rows = (y1 - corners[:, 1]) * self.scale
            draw.polygon(list(zip(cols.tolist(), rows.tolist(), strict=True)), fill=rgb)
        return np.asarray(image, dtype=np.uint8)
