#!/usr/bin/env python3
# Writes the seed corpus of fuzz_mesh (corpus/fuzz_mesh/): tiny meshes in
# each format of fuzz_mesh.cpp's kFormats, written here (no copies of
# ../shared/data), each file's first byte the index of its format. Valid
# files and broken ones (NaN, indices past the end, truncated). Run it again
# after changing kFormats; the files are committed.
import base64
import json
import os
import struct

FORMATS = ["obj", "ply", "stl", "off", "gltf", "glb", "fbx", "dae", "3ds", "x"]
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "fuzz_mesh")
os.makedirs(out, exist_ok=True)


def seed(name, fmt, content):
    if isinstance(content, str):
        content = content.encode()
    with open(os.path.join(out, name), "wb") as f:
        f.write(bytes([FORMATS.index(fmt)]) + content)


TRI = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
TETRA = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]

# OBJ
seed("obj_triangle.obj", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
seed("obj_tetra_groups_normals.obj", "obj",
     "o a\n" + "".join("v %g %g %g\n" % p for p in TETRA) + "vn 0 0 1\nvn 0 0 -1\n"
     "f 1//2 3//2 2//2\nf 1//1 2//1 4//1\ng b\nusemtl red\nf 1 4 3\nf 2 3 4\n")
seed("obj_quad_and_line.obj", "obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3 4\nl 1 3\np 2\n")
seed("obj_negative_indices.obj", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n")
seed("obj_missing_mtl.obj", "obj", "mtllib no-such.mtl\nusemtl x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
seed("obj_nan.obj", "obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
seed("obj_index_past_end.obj", "obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
seed("obj_nonmanifold_fan.obj", "obj",
     "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 2 5\nf 1 1 2\n")

# PLY
ply_header = ("ply\nformat {fmt} 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n"
              "element face {nf}\nproperty list uchar int vertex_indices\nend_header\n")
seed("ply_ascii_tetra.ply", "ply", ply_header.format(fmt="ascii", nv=4, nf=4)
     + "".join("%g %g %g\n" % p for p in TETRA) + "".join("3 %d %d %d\n" % f for f in TETRA_FACES))
binary = ply_header.format(fmt="binary_little_endian", nv=3, nf=1).encode()
binary += b"".join(struct.pack("<3f", *p) for p in TRI) + struct.pack("<B3i", 3, 0, 1, 2)
seed("ply_binary_triangle.ply", "ply", binary)
seed("ply_truncated.ply", "ply", binary[:-7])
# A vertex count of 4e9 in the header is not here: Assimp reserves memory for
# it, which the sanitizers make fatal (known-library-crashes/README.md).

# STL
seed("stl_ascii_triangle.stl", "stl",
     "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n")
stl = b"\0" * 80 + struct.pack("<I", 2)
for tri in (TRI, [(0, 0, 1), (1, 0, 1), (0, 1, 1)]):
    stl += struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *p) for p in tri) + b"\0\0"
seed("stl_binary_two.stl", "stl", stl)
seed("stl_binary_count_too_big.stl", "stl", stl[:80] + struct.pack("<I", 1000000) + stl[84:])

# OFF
seed("off_tetra.off", "off", "OFF\n4 4 6\n" + "".join("%g %g %g\n" % p for p in TETRA)
     + "".join("3 %d %d %d\n" % f for f in TETRA_FACES))
seed("off_bad_index.off", "off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")


# glTF 2.0: a triangle, its buffer inline as a data URI (.gltf) or as the BIN chunk (.glb)
def gltf_document(uri, node_extra=None):
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [dict({"mesh": 0, "translation": [1, 2, 3]}, **(node_extra or {}))],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": 42}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                        {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
    }
    if uri:
        doc["buffers"][0]["uri"] = uri
    return doc


buffer = b"".join(struct.pack("<3f", *p) for p in TRI) + struct.pack("<3H", 0, 1, 2)
data_uri = "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()
seed("gltf_triangle.gltf", "gltf", json.dumps(gltf_document(data_uri)))
seed("gltf_sheared_node.gltf", "gltf",
     json.dumps(gltf_document(data_uri, {"matrix": [1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]})))
broken = gltf_document(data_uri)
broken["accessors"][1]["count"] = 300
seed("gltf_count_past_buffer.gltf", "gltf", json.dumps(broken))


def glb(doc, binary):
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    binary += b"\0" * (-len(binary) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


seed("glb_triangle.glb", "glb", glb(gltf_document(None), buffer))
seed("glb_truncated.glb", "glb", glb(gltf_document(None), buffer)[:60])

# FBX 7.4 ASCII: one triangle (as tests/io/test_scene_import.cpp writes it)
seed("fbx_ascii_triangle.fbx", "fbx",
     "; FBX 7.4.0 project file\nFBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n"
     "GlobalSettings:  {\n\tVersion: 1000\n\tProperties70:  {\n"
     "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\",2.54\n\t}\n}\n"
     "Objects:  {\n\tGeometry: 1000, \"Geometry::tri\", \"Mesh\" {\n"
     "\t\tVertices: *9 {\n\t\t\ta: 0,0,0,1,0,0,0,1,0\n\t\t}\n"
     "\t\tPolygonVertexIndex: *3 {\n\t\t\ta: 0,1,-3\n\t\t}\n\t\tGeometryVersion: 124\n\t}\n"
     "\tModel: 2000, \"Model::tri\", \"Mesh\" {\n\t\tVersion: 232\n\t}\n}\n"
     "Connections:  {\n\tC: \"OO\",2000,0\n\tC: \"OO\",1000,2000\n}\n")

# COLLADA 1.4: one triangle in a visual scene
seed("dae_triangle.dae", "dae", """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
 <asset><unit meter="1"/><up_axis>Z_UP</up_axis></asset>
 <library_geometries><geometry id="g"><mesh>
  <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
   <technique_common><accessor source="#pa" count="3" stride="3">
    <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
   </accessor></technique_common></source>
  <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
  <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
 </mesh></geometry></library_geometries>
 <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene>
 </library_visual_scenes>
 <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""")


# 3DS: main chunk > editor > named object > triangle mesh (vertices, faces)
def chunk(tag, payload):
    return struct.pack("<HI", tag, 6 + len(payload)) + payload


vertices = chunk(0x4110, struct.pack("<H", 3) + b"".join(struct.pack("<3f", *p) for p in TRI))
faces = chunk(0x4120, struct.pack("<H4H", 1, 0, 1, 2, 0))
mesh3ds = chunk(0x4D4D, chunk(0x0002, struct.pack("<I", 3)) +
                chunk(0x3D3D, chunk(0x4000, b"tri\0" + chunk(0x4100, vertices + faces))))
seed("3ds_triangle.3ds", "3ds", mesh3ds)
seed("3ds_truncated.3ds", "3ds", mesh3ds[:40])

# DirectX .x text: one triangle
seed("x_triangle.x", "x", "xof 0303txt 0032\nMesh tri {\n 3;\n 0.0;0.0;0.0;,\n 1.0;0.0;0.0;,\n 0.0;1.0;0.0;;\n"
     " 1;\n 3;0,1,2;;\n}\n")
print("wrote", len(os.listdir(out)), "seeds to", out)
