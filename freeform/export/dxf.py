"""DXF: linework for CAD and CAM programs (ezdxf), in millimetres.

Every path is an LWPOLYLINE, closed where the path is, its points on the sheet in millimetres
(``export.sheet``: y up, the page's lower left corner at the origin); ``$INSUNITS`` 4
(millimetres) and ``$MEASUREMENT`` 1 (metric) in the header, the extents of the sheet in
``$EXTMIN``/``$EXTMAX``. Layers by what the machine does with them (``export.linework``):

| layer | colour (ACI) | holds |
| --- | --- | --- |
| CUT | 1, red | the holes (the cut mode's ``cut`` outlines) |
| FRAME | 5, blue | the piece's outline and a region frame's holes, cut last |
| ENGRAVE | 3, green | scored lines: the weave at the crossings; the plot mode's strokes |

ezdxf is an optional dependency (``pip install '.[workshop]'`` in a checkout).
"""

from __future__ import annotations

import io

#: DXF layer of each linework layer, and the layers' colours (AutoCAD colour index)
LAYER_OF = {"cut": "CUT", "frame": "FRAME", "engrave": "ENGRAVE", "plot": "ENGRAVE"}
COLOURS = {"CUT": 1, "FRAME": 5, "ENGRAVE": 3}
#: $INSUNITS of millimetres
MILLIMETRES = 4


def linework_dxf(lw, sheet) -> bytes:
    """The linework (``export.linework.Linework``, world units) on ``sheet`` (millimetres) as
    the bytes of a DXF R2010 file."""
    import ezdxf

    if sheet.unit != "mm":
        raise ValueError("a DXF is written in millimetres: give the sheet a physical size")
    doc = ezdxf.new("R2010", setup=False)
    doc.units = MILLIMETRES
    doc.header["$INSUNITS"] = MILLIMETRES
    doc.header["$MEASUREMENT"] = 1
    doc.header["$EXTMIN"] = (0.0, 0.0, 0.0)
    doc.header["$EXTMAX"] = (sheet.width, sheet.height, 0.0)
    for name, colour in COLOURS.items():
        doc.layers.add(name, color=colour)
    msp = doc.modelspace()
    for g in lw.layers:
        layer = LAYER_OF.get(g.name, "ENGRAVE")
        for z, closed in g.paths:
            p = sheet.page(z)
            msp.add_lwpolyline(
                list(zip(p.real.tolist(), p.imag.tolist(), strict=True)),
                format="xy",
                close=closed,
                dxfattribs={"layer": layer},
            )
    text = io.StringIO()
    doc.write(text)
    return text.getvalue().encode(doc.output_encoding)


__all__ = ["COLOURS", "LAYER_OF", "linework_dxf"]
