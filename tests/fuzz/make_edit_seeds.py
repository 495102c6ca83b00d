#!/usr/bin/env python3
# Writes the seed corpus of fuzz_edits (corpus/fuzz_edits/): edit streams in
# the byte language of edit_stream.h, each a small story (adds, moves far
# away, NaN and huge values, deletes, material and structure settings), so a
# campaign starts from streams that reach every edit. Run it again after
# changing the decoder; the files are committed.
import os
import struct

out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "fuzz_edits")
os.makedirs(out, exist_ok=True)

# opcodes (EditStream::next)
SPHERE, TRIANGLE, MESH, MOVE, SCALE, ROTATE, DELETE, SET_MATERIAL, ASSIGN, RENAME, CAMERA, SWITCH, MESHES, CHECK = range(14)
# special values (ByteSource::value, the index into kSpecial)
NAN, INF, NEG_INF, DENORM, NEG_DENORM, ZERO, NEG_ZERO, MAX, NEG_1E30, BIG, TINY, TINIER = range(12)


def v(x):
    """An ordinary value x (a multiple of 1/16 in [-8, 8))."""
    return [200, int(round(x * 16)) & 0xFF]


def s(index):
    """A special value."""
    return [index]


def raw(f):
    return [100] + list(struct.pack(">f", f))


def vec(*xs):
    return sum((x if isinstance(x, list) else v(x) for x in xs), [])


def obj(index):
    return [index]  # the index-th live object (modulo the count)


def missing():
    return [7]  # 7 % 8 == 7: an id that is not there


def add_sphere(pos, scale=None, material=0, at=None, ident=0):
    b = [SPHERE, ident] + vec(*pos)
    b += [1, 1] + vec(scale) if scale is not None else [0]
    b += [0, material]  # no rotation
    b += [2 * at + 1] if at is not None else [0]
    return b


def add_triangle(pos, corners, material=0):
    b = [TRIANGLE, 0] + vec(*pos) + [0, 0, material]
    for c in corners:
        b += vec(*c)
    return b + [0]


def add_mesh(pos, mesh=0):
    return [MESH, 0] + vec(*pos) + [0, 0, 0, mesh, 0]


def move(o, *t):
    return [MOVE] + o + vec(*t)


def scale(o, *k):
    return [SCALE] + o + [1] + vec(*k)


def rotate(o, w, x, y, z, normalise=True):
    return [ROTATE] + o + [1 if normalise else 0] + vec(w, x, y, z)


def delete(o):
    return [DELETE] + o + [1]


def switch(resolution, levels, branching, cells, threshold, skip=1):
    return [SWITCH, resolution, levels + 1, branching, cells] + vec(threshold) + [skip]


def seed(name, *steps):
    with open(os.path.join(out, name), "wb") as f:
        f.write(bytes(sum(steps, [])))


seed("check_only.bin", [CHECK])
seed("add_each_kind.bin", add_sphere((1, 2, 3), 0.5), add_triangle((0, 0, 0), [(0, 0, 0), (1, 0, 0), (0, 1, 0)]),
     add_mesh((3, 0, 0)), [CHECK], add_sphere((-1, -1, -1), at=0), [CHECK])
seed("move_far_and_back.bin", move(obj(0), 7.5, 0, 0), [CHECK], move(obj(0), [BIG], 0, 0), [CHECK],
     move(obj(1), [NEG_1E30], [BIG], 0), [CHECK], move(obj(0), 0, 0, 1), [CHECK])
seed("nan_and_inf_refused.bin", move(obj(0), [NAN], 0, 0), move(obj(1), 0, [INF], 0), scale(obj(2), [NEG_INF], 1, 1),
     rotate(obj(0), [NAN], 0, 0, 0), add_sphere(([NAN], 0, 0)), [CHECK])
seed("zero_denormal_scales.bin", scale(obj(0), [ZERO], 1, 1), scale(obj(1), [DENORM], [DENORM], [DENORM]),
     scale(obj(2), [TINY], 1, 1), scale(obj(0), [TINIER], 1, 1), [CHECK], scale(obj(3), [MAX], 1, 1), [CHECK])
seed("rotations.bin", rotate(obj(0), 1, 1, 0, 0), rotate(obj(1), 0.5, 0.5, 0.5, 0.5), rotate(obj(2), 2, 0, 0, 0, False),
     rotate(obj(3), [ZERO], [ZERO], [ZERO], [ZERO]), [CHECK])
seed("delete_all_then_add.bin", delete(obj(0)), delete(obj(0)), delete(obj(0)), delete(obj(0)), [CHECK],
     delete(missing()), add_sphere((0, 0, 0)), [CHECK], move(missing(), 1, 1, 1), [CHECK])
seed("materials.bin", [SET_MATERIAL, 0] + vec(0.5, 0.5, 0.5, 0.1, 0.8, 0.2, 16, 0.1, 0, 0, 0),
     [SET_MATERIAL, 2] + vec(1, 1, 1, 0, 1, 0, 8, 0, 1, 1, 1), [ASSIGN] + obj(0) + [2],
     [SET_MATERIAL, 0] + vec([NAN], 0, 0, 0, 0, 0, 0, 0, 0, 0, 0), [ASSIGN] + obj(1) + [9], [RENAME] + obj(2) + [5], [CHECK])
seed("camera.bin", [CAMERA] + vec(0, -5, 1, 0, 0, 0, 0, 0, 1, 45), [CAMERA] + vec(0, 0, 0, 0, 0, 0, 0, 0, 1, 45),
     [CAMERA] + vec(0, -5, 1, 0, 0, 0, 0, 0, 1, [NAN]), [CHECK])
seed("switch_settings.bin", switch(8, 2, 4, 2, 3), [CHECK], move(obj(0), 7.9, 7.9, 7.9), [CHECK], switch(0, 0, 2, 3, 1.5),
     move(obj(0), [BIG], 0, 0), [CHECK], switch(250, 0, 3, 1, [NAN]), [CHECK])
seed("meshes.bin", [MESHES, 1], add_mesh((1, 1, 1), mesh=1), [CHECK], [MESHES, 0], delete(obj(4)), [MESHES, 0], [CHECK])
seed("raw_floats.bin", move(obj(0), raw(1.17549435e-38), raw(-3.4e38), raw(6.0e-39)), [CHECK],
     add_triangle((0, 0, 0), [(raw(1e-7), 0, 0), (0, raw(1e-7), 0), (0, 0, raw(1e-7))]), [CHECK])
seed("coalesced_moves.bin", *[move(obj(0), 0.25 * i, 0, 0) for i in range(12)], scale(obj(0), 2, 2, 2),
     rotate(obj(0), 1, 0, 1, 0), [CHECK])
print("wrote", len(os.listdir(out)), "seeds to", out)
