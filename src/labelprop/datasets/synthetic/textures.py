"""Procedural albedo textures, generated once per scene as square tiles.

Looking up a precomputed tile costs one gather per pixel, so rendering stays fast however
elaborate the pattern. Tiles are periodic, so tiled surfaces show no seams.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TEXTURE_SIZE = 256
"""Side of every texture tile in texels."""

Color = tuple[float, float, float]


@dataclass(frozen=True)
class Material:
    """The look of a surface.

    kind: which pattern generator draws the tile (a key of `PATTERNS`).
    color, color2: base colours, RGB in [0, 1] (color2 is used by two-colour patterns).
    tile_m: metres one tile covers when repeated over a surface; None stretches the tile once
        over every face (pictures, windows, screens, book covers).
    """

    kind: str
    color: Color
    color2: Color = (0.0, 0.0, 0.0)
    tile_m: float | None = 1.0


def periodic_noise(rng: np.random.Generator, size: int, feature_px: float) -> np.ndarray:
    """Tileable smooth noise with zero mean and unit std, features about `feature_px` wide."""
    white = rng.standard_normal((size, size))
    k2 = np.fft.fftfreq(size)[:, None] ** 2 + np.fft.rfftfreq(size)[None, :] ** 2
    smooth = np.fft.irfft2(np.fft.rfft2(white) * np.exp(-k2 * (np.pi * feature_px) ** 2 / 2), s=white.shape)
    return (smooth - smooth.mean()) / (smooth.std() + 1e-12)


def _coords(size: int) -> tuple[np.ndarray, np.ndarray]:
    """Texel coordinates in [0, 1): u along columns, v along rows."""
    c = np.arange(size) / size
    return np.meshgrid(c, c)


def _tint(color: Color, shade: np.ndarray) -> np.ndarray:
    return np.asarray(color)[None, None, :] * shade[..., None]


def plain(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Paint: nearly uniform, with the faint low-frequency blotches of real walls."""
    return _tint(m.color, 1 + 0.04 * periodic_noise(rng, size, size / 6) + 0.01 * periodic_noise(rng, size, 2))


def wood(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Wood grain: bands along u, warped by smooth noise, plus fine fibre noise."""
    u, v = _coords(size)
    warp = periodic_noise(rng, size, size / 4)
    grain = 0.5 + 0.5 * np.sin(2 * np.pi * (12 * v + 0.8 * warp + 0.05 * np.sin(2 * np.pi * u)))
    return _tint(m.color, 0.85 + 0.22 * grain**3 + 0.04 * periodic_noise(rng, size, 1.5))


def planks(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Floor boards: wood grain, a brightness per board, dark seams between boards."""
    n_boards = 4
    _, v = _coords(size)
    board = np.floor(v * n_boards).astype(int)
    board_gain = 1 + 0.12 * rng.standard_normal(n_boards)
    seam = (v * n_boards) % 1 < 0.03
    texture = wood(m, rng, size) * board_gain[board][..., None]
    texture[seam] *= 0.5
    return texture


def fabric(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Cloth: fine weave and fibre noise over slow folds in brightness."""
    u, v = _coords(size)
    weave = np.sin(2 * np.pi * 64 * u) * np.sin(2 * np.pi * 64 * v)
    shade = 1 + 0.05 * weave + 0.07 * periodic_noise(rng, size, 1.2) + 0.08 * periodic_noise(rng, size, size / 5)
    return _tint(m.color, shade)


def stripes(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Two-colour stripes across v (blind slats, striped prints)."""
    _, v = _coords(size)
    band = (v * 8) % 1 < 0.5
    colors = np.where(band[..., None], np.asarray(m.color), np.asarray(m.color2))
    return colors * (1 + 0.03 * periodic_noise(rng, size, 2))[..., None]


def checker(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Two-colour checkerboard (floor tiles, printed boxes) with grout lines."""
    u, v = _coords(size)
    cells = 4
    odd = (np.floor(u * cells) + np.floor(v * cells)) % 2 == 1
    colors = np.where(odd[..., None], np.asarray(m.color), np.asarray(m.color2))
    grout = ((u * cells) % 1 < 0.02) | ((v * cells) % 1 < 0.02)
    colors[grout] *= 0.7
    return colors * (1 + 0.03 * periodic_noise(rng, size, 3))[..., None]


def cardboard(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Boxes: mottled surface with a tape strip across the middle."""
    _, v = _coords(size)
    texture = _tint(m.color, 1 + 0.08 * periodic_noise(rng, size, 6) + 0.04 * periodic_noise(rng, size, 1.5))
    tape = np.abs(v - 0.5) < 0.06
    texture[tape] = texture[tape] * 0.6 + 0.4 * np.asarray(m.color2)
    return texture


def _frame_border(texture: np.ndarray, width: float, color: Color) -> np.ndarray:
    u, v = _coords(texture.shape[0])
    edge = (u < width) | (u > 1 - width) | (v < width) | (v > 1 - width)
    texture[edge] = color
    return texture


def picture(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """A painting or photo: smooth colourful blobs inside a frame."""
    palette = rng.uniform(0.05, 0.95, (4, 3))
    fields = np.stack([periodic_noise(rng, size, size / rng.uniform(4, 12)) for _ in palette])
    weights = np.exp(3 * fields)
    weights /= weights.sum(0)
    texture = np.einsum("kij,kc->ijc", weights, palette)
    return _frame_border(texture, 0.06, m.color)


def window(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """A window: bright sky-to-ground view through glass, white frame and a cross bar."""
    u, v = _coords(size)
    sky = np.asarray(m.color2)[None, None, :] * (1 - 0.25 * v)[..., None]
    view = sky + 0.05 * periodic_noise(rng, size, size / 8)[..., None]
    bar = (np.abs(u - 0.5) < 0.025) | (np.abs(v - 0.4) < 0.025)
    view[bar] = m.color
    return _frame_border(view, 0.05, m.color)


def screen(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """A switched-off television: dark glass with a faint reflection and a bezel."""
    u, v = _coords(size)
    glass = 0.06 + 0.08 * np.clip(1 - np.hypot(u - 0.3, v - 0.3) * 1.5, 0, 1)
    texture = _tint(m.color, glass / 0.1)
    return _frame_border(texture, 0.04, m.color2)


def book(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """A book cover: solid colour with two contrasting bands and a little wear."""
    _, v = _coords(size)
    texture = _tint(m.color, 1 + 0.05 * periodic_noise(rng, size, 3))
    band = (np.abs(v - 0.2) < 0.04) | (np.abs(v - 0.8) < 0.04)
    texture[band] = m.color2
    return texture


def glass(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Glass (table tops, glazed doors): a pale tint with faint diagonal reflections. The
    sensor's pattern passes through it, so a depth model may treat it as returning nothing."""
    u, v = _coords(size)
    streak = np.clip(np.sin(2 * np.pi * (u + v)) - 0.6, 0, None) * 0.4
    return _tint(m.color, 0.92 + streak + 0.02 * periodic_noise(rng, size, size / 8))


def metal(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Brushed metal (stands, legs, handles): fine streaks along u and a bright sheen band;
    glossy, so a depth model may drop it where it faces the sensor."""
    _, v = _coords(size)
    brushed = np.repeat(periodic_noise(rng, size, 1.0)[:, :1], size, axis=1)
    from_band = (v - 0.35 + 0.5) % 1 - 0.5  # periodic, so the tile has no seam
    sheen = 0.35 * np.exp(-(from_band**2) / 0.02)
    return _tint(m.color, 0.85 + sheen + 0.05 * brushed)


def leaves(m: Material, rng: np.random.Generator, size: int) -> np.ndarray:
    """Foliage: blotches of light and dark leaves at two scales."""
    blotch = np.tanh(1.5 * periodic_noise(rng, size, size / 24))
    return _tint(m.color, 0.8 + 0.3 * blotch + 0.08 * periodic_noise(rng, size, 2))


PATTERNS = {
    "plain": plain,
    "wood": wood,
    "planks": planks,
    "fabric": fabric,
    "stripes": stripes,
    "checker": checker,
    "cardboard": cardboard,
    "picture": picture,
    "window": window,
    "screen": screen,
    "book": book,
    "glass": glass,
    "metal": metal,
    "leaves": leaves,
}
"""Texture kind -> pattern generator; a material's `kind` is one of these keys."""


def known_material_kinds() -> frozenset[str]:
    """Every texture kind a material may have (settings naming kinds are checked against it)."""
    return frozenset(PATTERNS)


def make_texture(material: Material, rng: np.random.Generator, size: int = TEXTURE_SIZE) -> np.ndarray:
    """The (size, size, 3) uint8 albedo tile of a material."""
    texture = PATTERNS[material.kind](material, rng, size)
    return np.clip(np.rint(texture * 255), 0, 255).astype(np.uint8)
