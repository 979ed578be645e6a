"""3MF (the 3D Manufacturing Format's core specification) of one or more closed meshes.

Written here rather than through trimesh, whose writer declares ``unit="millimeter"``
whatever its coordinates are in and gives every object a random UUID: this one declares the
unit the coordinates are in (``millimeter`` or ``inch``: slicers scale by it), names each
object (``finger-0``, ``palm``, ... as the GLB's nodes), and writes the same bytes for the
same part (a fixed time stamp in the zip, coordinates in the shortest form that reads back
to the same float64).
"""

from __future__ import annotations

import io
import zipfile

import numpy as np

__all__ = ["THREEMF_UNITS", "to_3mf_objects"]

# the 3MF core specification's unit names
THREEMF_UNITS = {"mm": "millimeter", "in": "inch", "m": "meter"}
_CORE = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
_MODEL_TYPE = "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"
_CONTENT_TYPES = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
    '<Default Extension="rels" '
    'ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
    '<Default Extension="model" '
    'ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>'
    "</Types>\n"
)
_RELS = (
    '<?xml version="1.0" encoding="UTF-8"?>\n'
    '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
    f'<Relationship Target="/3D/3dmodel.model" Id="rel0" Type="{_MODEL_TYPE}"/>'
    "</Relationships>\n"
)
# every member's time stamp: the zip's bytes depend on the part alone
_STAMP = (2000, 1, 1, 0, 0, 0)


def _mesh_xml(vertices: np.ndarray, faces: np.ndarray) -> str:
    coords = [repr(float(v)) for v in np.asarray(vertices, dtype=float).ravel()]
    verts = "".join(
        f'<vertex x="{x}" y="{y}" z="{z}"/>'
        for x, y, z in zip(coords[0::3], coords[1::3], coords[2::3], strict=True)
    )
    tris = "".join(
        f'<triangle v1="{a}" v2="{b}" v3="{c}"/>' for a, b, c in np.asarray(faces, dtype=int)
    )
    return f"<mesh><vertices>{verts}</vertices><triangles>{tris}</triangles></mesh>"


def to_3mf_objects(objects, units: str, title: str) -> bytes:
    """``objects``: (name, vertices (n, 3), faces (m, 3)) closed, outward-wound meshes in
    ``units`` (``mm``, ``in`` or ``m``); the 3MF package's bytes, one build item each."""
    body = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<model unit="{THREEMF_UNITS[units]}" xml:lang="en-US" xmlns="{_CORE}">',
        f'<metadata name="Title">{_escape(title)}</metadata>',
        '<metadata name="Application">shapecli</metadata>',
        "<resources>",
    ]
    for k, (name, vertices, faces) in enumerate(objects, start=1):
        body.append(f'<object id="{k}" name="{_escape(name)}" type="model">')
        body.append(_mesh_xml(vertices, faces))
        body.append("</object>")
    body.append("</resources>")
    body.append("<build>")
    body += [f'<item objectid="{k}"/>' for k in range(1, len(objects) + 1)]
    body += ["</build>", "</model>", ""]
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as z:
        for member, text in (
            ("[Content_Types].xml", _CONTENT_TYPES),
            ("_rels/.rels", _RELS),
            ("3D/3dmodel.model", "\n".join(body)),
        ):
            info = zipfile.ZipInfo(member, date_time=_STAMP)
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, text.encode())
    return buffer.getvalue()


def _escape(text: str) -> str:
    """XML text and attribute values (xml.sax.saxutils would import urllib)."""
    for plain, entity in (("&", "&amp;"), ("<", "&lt;"), (">", "&gt;"), ('"', "&quot;")):
        text = text.replace(plain, entity)
    return text
