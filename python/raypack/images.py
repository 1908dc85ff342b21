"""Linear float images to 8-bit sRGB and PNG files, with numpy and zlib only."""
import struct
import zlib

import numpy as np


def to_srgb8(image):
    """(H, W, 3) linear floats -> (H, W, 3) uint8 sRGB, as `raypack render` writes PNGs.

    Values are clamped to [0, 1] (NaN gives 0), encoded with the sRGB curve
    and rounded to the nearest of 0..255 (halves up).
    """
    v = np.nan_to_num(np.asarray(image, dtype=np.float32), nan=0.0)
    v = np.clip(v, np.float32(0.0), np.float32(1.0))
    encoded = np.where(
        v <= np.float32(0.0031308),
        np.float32(12.92) * v,
        np.float32(1.055) * np.power(v, np.float32(1.0 / 2.4)) - np.float32(0.055),
    )
    # Half away from zero, as C's lround.
    return np.floor((encoded * np.float32(255.0)).astype(np.float64) + 0.5).astype(np.uint8)


def _chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def write_png(path, image):
    """Writes an (H, W, 3) image to `path` as an 8-bit RGB PNG tagged sRGB.

    A float image is linear light (what Scene.render returns) and is encoded
    with to_srgb8; a uint8 image is written as it is.
    """
    pixels = np.asarray(image)
    if pixels.dtype != np.uint8:
        pixels = to_srgb8(pixels)
    if pixels.ndim != 3 or pixels.shape[2] != 3 or pixels.shape[0] == 0 or pixels.shape[1] == 0:
        raise ValueError(f"image: expected shape (H, W, 3), got {pixels.shape}")
    height, width = pixels.shape[:2]
    # Each row starts with filter type 0 (none).
    rows = np.concatenate([np.zeros((height, 1), np.uint8), pixels.reshape(height, width * 3)], axis=1)
    png = b"\x89PNG\r\n\x1a\n"
    png += _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += _chunk(b"sRGB", b"\x00")  # perceptual rendering intent
    png += _chunk(b"IDAT", zlib.compress(rows.tobytes(), 6))
    png += _chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)
