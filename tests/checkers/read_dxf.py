"""Independent DXF reader for the tests: strict ezdxf read plus audit, printed as JSON.

Usage: python3 read_dxf.py FILE.dxf
"""
import json
import sys

import ezdxf

doc = ezdxf.readfile(sys.argv[1])  # strict: raises on a malformed file
auditor = doc.audit()
entities = []
for e in doc.modelspace():
    item = {"type": e.dxftype(), "layer": e.dxf.layer, "color": e.dxf.color}
    if e.dxftype() == "LWPOLYLINE":
        item["points"] = [list(p[:2]) for p in e.get_points()]
        item["closed"] = bool(e.closed)
    elif e.dxftype() == "POLYLINE":
        item["points"] = [[v.dxf.location.x, v.dxf.location.y] for v in e.vertices]
        item["closed"] = bool(e.is_closed)
    elif e.dxftype() == "CIRCLE":
        item["center"] = [e.dxf.center.x, e.dxf.center.y]
        item["radius"] = e.dxf.radius
    elif e.dxftype() == "TEXT":
        item["text"] = e.dxf.text
    entities.append(item)
print(json.dumps({
    "version": doc.dxfversion,
    "insunits": doc.header.get("$INSUNITS"),
    "measurement": doc.header.get("$MEASUREMENT"),
    "layers": {layer.dxf.name: layer.dxf.color for layer in doc.layers},
    "audit_errors": len(auditor.errors),
    "entities": entities,
}))
