"""Small glTF files written here by hand (json + struct), independently of
lightopt's own writer, so the reader is tested on files it did not make."""
import base64
import json
import struct

import numpy as np

TARGET_ON_TABLE = 0.163  # 500 lx on albedo 0.7: 0.7 * 500 / 683 / pi


def quad_grid(corner, u, v, n):
    """(n+1)^2 vertices and 2 n^2 triangles facing cross(u, v)."""
    corner, u, v = (np.asarray(a, dtype=np.float64) for a in (corner, u, v))
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="xy")
    points = corner + (i[..., None] / n) * u + (j[..., None] / n) * v
    normal = np.cross(u, v)
    normal /= np.linalg.norm(normal)
    index = lambda a, b: b * (n + 1) + a
    tris = []
    for b in range(n):
        for a in range(n):
            tris += [(index(a, b), index(a + 1, b), index(a + 1, b + 1)),
                     (index(a, b), index(a + 1, b + 1), index(a, b + 1))]
    return points.reshape(-1, 3), np.tile(normal, ((n + 1) ** 2, 1)), np.array(tris)


def room_primitives():
    """A 6 x 3 x 4 m room (glTF is y-up) seen from inside, and a table top
    with the target on it. Returns a list of (positions, normals, triangles,
    colour or None)."""
    faces = [  # corner, u, v with cross(u, v) pointing into the room
        ((0, 0, 0), (0, 0, 4), (6, 0, 0)),    # floor y = 0, up
        ((0, 3, 0), (6, 0, 0), (0, 0, 4)),    # ceiling, down
        ((0, 0, 0), (6, 0, 0), (0, 3, 0)),    # z = 0
        ((0, 0, 4), (0, 3, 0), (6, 0, 0)),    # z = 4
        ((0, 0, 0), (0, 3, 0), (0, 0, 4)),    # x = 0
        ((6, 0, 0), (0, 0, 4), (0, 3, 0)),    # x = 6
    ]
    primitives = [quad_grid(c, u, v, 8) + (None,) for c, u, v in faces]
    p, n, t = quad_grid((2.4, 0.75, 2.5), (1.2, 0, 0), (0, 0, -1.0), 6)
    colour = np.tile([TARGET_ON_TABLE, TARGET_ON_TABLE, TARGET_ON_TABLE, 1.0], (len(p), 1))
    primitives.append((p, n, t, colour))
    return primitives


class GltfBuilder:
    def __init__(self):
        self.blob = bytearray()
        self.doc = {"asset": {"version": "2.0"}, "buffers": [], "bufferViews": [], "accessors": [],
                    "meshes": [], "nodes": [], "scenes": [{"nodes": []}], "scene": 0,
                    "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.7, 0.7, 1.0]}}]}

    def accessor(self, array, component, kind, count=None):
        data = np.ascontiguousarray(array).tobytes()
        while len(self.blob) % 4:
            self.blob.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(data)})
        self.blob += data
        accessor = {"bufferView": len(self.doc["bufferViews"]) - 1, "componentType": component,
                    "type": kind, "count": count if count is not None else len(array)}
        if kind == "VEC3" and component == 5126:
            accessor["min"] = np.min(array, axis=0).tolist()
            accessor["max"] = np.max(array, axis=0).tolist()
        self.doc["accessors"].append(accessor)
        return len(self.doc["accessors"]) - 1

    def add_mesh(self, primitives):
        prims = []
        for positions, normals, triangles, colour in primitives:
            attributes = {"POSITION": self.accessor(positions.astype(np.float32), 5126, "VEC3"),
                          "NORMAL": self.accessor(normals.astype(np.float32), 5126, "VEC3")}
            if colour is not None:
                attributes["COLOR_0"] = self.accessor(colour.astype(np.float32), 5126, "VEC4")
            indices = self.accessor(triangles.astype(np.uint32).reshape(-1), 5125, "SCALAR")
            prims.append({"attributes": attributes, "indices": indices, "material": 0})
        self.doc["meshes"].append({"primitives": prims})
        self.doc["nodes"].append({"mesh": len(self.doc["meshes"]) - 1})
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)

    def add_point_light(self, position, watts, colour=(1, 1, 1), kind="point"):
        lights = self.doc.setdefault("extensions", {}).setdefault("KHR_lights_punctual", {"lights": []})["lights"]
        lights.append({"type": kind, "color": list(colour), "intensity": watts * 683 / (4 * np.pi)})
        self.doc.setdefault("extensionsUsed", ["KHR_lights_punctual"])
        self.doc["nodes"].append({"translation": list(position),
                                  "extensions": {"KHR_lights_punctual": {"light": len(lights) - 1}}})
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)

    def write(self, path):
        uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.blob)).decode()
        self.doc["buffers"] = [{"byteLength": len(self.blob), "uri": uri}]
        path.write_text(json.dumps(self.doc))
        return path

    def write_glb(self, path):
        self.doc["buffers"] = [{"byteLength": len(self.blob)}]
        text = json.dumps(self.doc).encode()
        text += b" " * (-len(text) % 4)
        blob = bytes(self.blob) + b"\0" * (-len(self.blob) % 4)
        body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
        path.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
        return path


def room(path, lights=((3.0, 2.8, 2.0, 40.0),), binary=False):
    builder = GltfBuilder()
    builder.add_mesh(room_primitives())
    for x, y, z, watts in lights:
        builder.add_point_light((x, y, z), watts)
    return builder.write_glb(path) if binary else builder.write(path)


def edited_room(path, change):
    """Writes the room to path, lets `change` edit its JSON, returns path."""
    room(path)
    doc = json.loads(path.read_text())
    change(doc)
    path.write_text(json.dumps(doc))
    return path


def add_accessor(doc, array, component, kind):
    """Appends array to the embedded buffer of a document written by
    GltfBuilder.write, as a new accessor; returns its index."""
    builder = GltfBuilder()
    builder.doc = doc
    builder.blob = bytearray(base64.b64decode(doc["buffers"][0]["uri"].split(",", 1)[1]))
    accessor = builder.accessor(array, component, kind)
    doc["buffers"][0] = {"byteLength": len(builder.blob), "uri": "data:application/octet-stream;base64,"
                         + base64.b64encode(bytes(builder.blob)).decode()}
    return accessor
