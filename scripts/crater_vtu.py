"""Read crater's particle VTU files (base64, UInt32 headers, zlib) into numpy.

Used by the plotting scripts; needs only numpy. Example:
    from crater_vtu import read_vtu
    pts, fields = read_vtu("output/rings/particles_00010.vtu")
"""
import base64
import re
import struct
import zlib

import numpy as np

_TYPES = {"Float32": np.float32, "Float64": np.float64, "Int32": np.int32,
          "UInt8": np.uint8}


def _decode(data, kind, compressed):
    """One binary DataArray: base64 of a UInt32 header and the values,
    zlib-compressed in blocks when the file names a compressor."""
    if not compressed:
        raw = base64.b64decode(data)
        nbytes = struct.unpack("<I", raw[:4])[0]
        return np.frombuffer(raw[4:4 + nbytes], dtype=_TYPES[kind])
    # Header [n_blocks, block size, last block size, compressed sizes...],
    # encoded on its own, then the compressed blocks.
    first = base64.b64decode(data[:8])
    n_blocks = struct.unpack("<I", first[:4])[0]
    header_bytes = 4 * (3 + n_blocks)
    header_chars = 4 * ((header_bytes + 2) // 3)
    header = struct.unpack("<%dI" % (3 + n_blocks),
                           base64.b64decode(data[:header_chars])[:header_bytes])
    blob = base64.b64decode(data[header_chars:])
    out, at = [], 0
    for size in header[3:]:
        out.append(zlib.decompress(blob[at:at + size]))
        at += size
    return np.frombuffer(b"".join(out), dtype=_TYPES[kind])


def read_vtu(path):
    """Points and point fields of a particle VTU file (crater's own binary
    format or deal.II's zlib-compressed one)."""
    text = open(path).read()
    compressed = 'compressor="vtkZLibDataCompressor"' in text
    arrays = {}
    for m in re.finditer(r'<DataArray ([^>]*)format="binary">\s*'
                         r'([A-Za-z0-9+/=]+)\s*</DataArray>', text):
        attributes = dict(re.findall(r'(\w+)="([^"]*)"', m.group(1)))
        name = attributes.get("Name", "Points")
        ncomp = int(attributes.get("NumberOfComponents", "1"))
        values = _decode(m.group(2), attributes["type"], compressed)
        arrays[name] = values.reshape(-1, ncomp) if ncomp > 1 else values
    points = arrays.pop("Points")
    for k in ("connectivity", "offsets", "types"):
        arrays.pop(k, None)
    return points, arrays


def read_pvd(path):
    """[(time, vtu path)] of a ParaView series."""
    import os
    base = os.path.dirname(path)
    return [(float(t), os.path.join(base, f)) for t, f in
            re.findall(r'timestep="([^"]+)".*?file="([^"]+)"', open(path).read())]
