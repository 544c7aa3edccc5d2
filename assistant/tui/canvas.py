"""A braille canvas: 2 × 4 dots per terminal cell, one colour per cell, drawn with numpy.

Why braille: a terminal cell is about twice as tall as it is wide, so its 2 × 4 braille dots are
square; a 30 × 20-cell panel at 80 × 24 gives a 60 × 80 grid, fine enough to show a 6 mm
finger beside a 12 mm handle once the view is zoomed to the object. Shapes are painted as layers;
where several land in one cell the highest layer's colour wins and all their dots show.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
from rich.style import Style
from rich.text import Text

_DOT_BITS = np.array([[0x01, 0x08], [0x02, 0x10], [0x04, 0x20], [0x40, 0x80]], dtype=np.uint8)
"""Bit of each dot in a braille cell, by (row, column) within the cell (U+2800 + bits)."""

Point = tuple[float, float]


class Canvas:
    """A grid of ``cols`` × ``rows`` cells, addressed in dots (x right, y down).

    Args:
        cols: width in cells.
        rows: height in cells.
        styles: the style of each layer, by layer number (1 upward; 0 is empty).
    """

    def __init__(self, cols: int, rows: int, styles: Sequence[str]):
        self.cols = max(1, cols)
        self.rows = max(1, rows)
        self.width = self.cols * 2
        self.height = self.rows * 4
        self._layers = np.zeros((self.height, self.width), dtype=np.uint8)
        self._styles = [Style.parse(s) for s in ("", *styles)]
        self._labels: dict[tuple[int, int], tuple[str, int]] = {}

    def fill_polygon(self, points: Sequence[Point], layer: int) -> None:
        """Fill the convex hull of ``points`` (dot coordinates); at least a dot is drawn."""
        hull = convex_hull(points)
        if len(hull) < 3:
            for a, b in itertools.pairwise(hull):
                self.line(a, b, layer)
            if hull:
                self.dot(hull[0], layer)
            return
        xs = [p[0] for p in hull]
        ys = [p[1] for p in hull]
        x0, x1 = max(0, int(np.floor(min(xs)))), min(self.width - 1, int(np.ceil(max(xs))))
        y0, y1 = max(0, int(np.floor(min(ys)))), min(self.height - 1, int(np.ceil(max(ys))))
        if x0 > x1 or y0 > y1:
            return
        gx, gy = np.meshgrid(np.arange(x0, x1 + 1) + 0.5, np.arange(y0, y1 + 1) + 0.5)
        inside = np.ones(gx.shape, dtype=bool)
        n = len(hull)
        for i in range(n):
            (ax, ay), (bx, by) = hull[i], hull[(i + 1) % n]
            # Counter-clockwise hull in a y-down grid: inside is where the cross product is >= 0,
            # with half a dot of slack so thin shapes still show.
            cross = (bx - ax) * (gy - ay) - (by - ay) * (gx - ax)
            length = max(1e-9, float(np.hypot(bx - ax, by - ay)))
            inside &= cross / length >= -0.5
        region = self._layers[y0 : y1 + 1, x0 : x1 + 1]
        np.maximum(region, np.where(inside, layer, 0).astype(np.uint8), out=region)
        if not inside.any():
            self.dot((sum(xs) / n, sum(ys) / n), layer)

    def line(self, a: Point, b: Point, layer: int, *, dashed: bool = False) -> None:
        """A straight line between two dot positions (clipped to the canvas)."""
        steps = int(max(abs(b[0] - a[0]), abs(b[1] - a[1]))) + 1
        if steps > 4 * (self.width + self.height):
            steps = 4 * (self.width + self.height)
        t = np.linspace(0.0, 1.0, steps + 1)
        xs = np.floor(a[0] + (b[0] - a[0]) * t).astype(int)
        ys = np.floor(a[1] + (b[1] - a[1]) * t).astype(int)
        if dashed:
            keep = (np.arange(len(t)) // 2) % 2 == 0
            xs, ys = xs[keep], ys[keep]
        ok = (xs >= 0) & (xs < self.width) & (ys >= 0) & (ys < self.height)
        xs, ys = xs[ok], ys[ok]
        self._layers[ys, xs] = np.maximum(self._layers[ys, xs], layer)

    def dot(self, p: Point, layer: int) -> None:
        x, y = int(np.floor(p[0])), int(np.floor(p[1]))
        if 0 <= x < self.width and 0 <= y < self.height:
            self._layers[y, x] = max(self._layers[y, x], layer)

    def label(self, p: Point, text: str, layer: int, *, under: int | None = None) -> bool:
        """Write ``text`` in the cells from dot position ``p`` (over any drawing there).

        With ``under`` given, nothing is written if a cell it would cover holds a drawing of
        that layer or above, or another label (a name must not hide the fingers). Returns
        whether it was written.
        """
        col, row = int(p[0] // 2), int(p[1] // 4)
        if not 0 <= row < self.rows:
            return False
        col = min(max(0, col), max(0, self.cols - len(text)))
        if under is not None:
            cells = self._layers[4 * row : 4 * row + 4, 2 * col : 2 * (col + len(text))]
            if cells.size and int(cells.max()) >= under:
                return False
            if any((row, col + i) in self._labels for i in range(len(text))):
                return False
        for i, ch in enumerate(text):
            if 0 <= col + i < self.cols:
                self._labels[(row, col + i)] = (ch, layer)
        return True

    def to_text(self) -> Text:
        """The canvas as rich ``Text``, one line per cell row."""
        h, w = self.rows, self.cols
        cells = self._layers.reshape(h, 4, w, 2)
        bits = ((cells > 0) * _DOT_BITS[None, :, None, :]).sum(axis=(1, 3)).astype(np.int64)
        top = cells.max(axis=(1, 3))
        text = Text(no_wrap=True, overflow="crop")
        for row in range(h):
            run_style = -1
            run: list[str] = []
            for col in range(w):
                labelled = self._labels.get((row, col))
                if labelled is not None:
                    ch, layer = labelled
                else:
                    b = int(bits[row, col])
                    ch = chr(0x2800 + b) if b else " "
                    layer = int(top[row, col])
                if layer != run_style and run:
                    text.append("".join(run), self._styles[run_style] if run_style > 0 else None)
                    run = []
                run_style = layer
                run.append(ch)
            if run:
                text.append("".join(run), self._styles[run_style] if run_style > 0 else None)
            if row < h - 1:
                text.append("\n")
        return text


def convex_hull(points: Sequence[Point]) -> list[Point]:
    """Andrew's monotone chain; counter-clockwise on screen (y down), no repeated points."""
    pts = sorted(set((float(x), float(y)) for x, y in points))
    if len(pts) <= 2:
        return pts

    def cross(o: Point, a: Point, b: Point) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[Point] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]
