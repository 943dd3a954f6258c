"""Read crater's particle VTU files (binary base64, UInt32 headers) into numpy.

Used by the plotting scripts; needs only numpy. Example:
    from crater_vtu import read_vtu
    pts, fields = read_vtu("output/rings/particles_00010.vtu")
"""
import base64
import re
import struct

import numpy as np

_TYPES = {"Float32": np.float32, "Float64": np.float64, "Int32": np.int32,
          "UInt8": np.uint8}


def read_vtu(path):
    text = open(path).read()
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="([^"]+)" '
                         r'NumberOfComponents="(\d+)" format="binary">\s*'
                         r'([A-Za-z0-9+/=]+)\s*</DataArray>', text):
        kind, name, ncomp, data = m.group(1), m.group(2), int(m.group(3)), m.group(4)
        raw = base64.b64decode(data)
        nbytes = struct.unpack("<I", raw[:4])[0]
        values = np.frombuffer(raw[4:4 + nbytes], dtype=_TYPES[kind])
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
