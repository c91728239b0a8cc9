# How exactly Blender imports a BVH that MotionLab wrote: run inside Blender,
#   blender --background --factory-startup --python bench/blender_bvh_accuracy.py -- FILE.bvh...
# For each file, the joint positions of every frame are computed here in double precision from
# the BVH text (the reference), the file is imported with Blender's own BVH importer (rotation
# mode NATIVE, scale 1, Y up), and the world position of every bone's head is compared with the
# reference on every frame. Prints, per file: frames, joints, the largest and the mean position
# error in the file's length units, and the frame and joint of the largest. Used to choose the
# default BVH channel order of `motionlab-cli convert` (docs/BENCHMARKS.md).
import builtins
import math
import sys

import bpy
from mathutils import Vector

# Debian 12's Blender 3.4 runs on Python 3.11, where the importer's open(path, "rU") is an
# error ("invalid mode: 'rU'"): give the importer's module an open() without the "U".
import io_anim_bvh.import_bvh as _import_bvh  # noqa: E402

_import_bvh.open = lambda path, mode="r", *args, **kwargs: builtins.open(
    path, mode.replace("U", ""), *args, **kwargs)


def parse_bvh(path):
    tokens = open(path).read().split()
    joints = []  # (name, parent index, offset, channels)
    stack = []
    i = 0
    while tokens[i] != "MOTION":
        t = tokens[i]
        if t in ("ROOT", "JOINT"):
            joints.append([tokens[i + 1], stack[-1] if stack else -1, None, []])
            i += 2
        elif t == "End":  # End Site: skipped (no channels, no bone head)
            depth = 0
            i += 2
            while True:
                if tokens[i] == "{":
                    depth += 1
                elif tokens[i] == "}":
                    depth -= 1
                    if depth == 0:
                        i += 1
                        break
                i += 1
        elif t == "{":
            stack.append(len(joints) - 1)
            i += 1
        elif t == "}":
            stack.pop()
            i += 1
        elif t == "OFFSET":
            joints[-1][2] = [float(v) for v in tokens[i + 1:i + 4]]
            i += 4
        elif t == "CHANNELS":
            n = int(tokens[i + 1])
            joints[-1][3] = tokens[i + 2:i + 2 + n]
            i += 2 + n
        else:
            i += 1
    frames = int(tokens[i + 2])
    i += 6  # MOTION Frames: N Frame Time: T
    values = [float(v) for v in tokens[i:]]
    width = sum(len(j[3]) for j in joints)
    return joints, [values[f * width:(f + 1) * width] for f in range(frames)]


def axis_rotation(axis, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    if axis == "X":
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == "Y":
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(3)) for c in range(3)] for r in range(3)]


def apply(m, v):
    return [sum(m[r][k] * v[k] for k in range(3)) for r in range(3)]


def reference_positions(joints, frame):
    rotations, positions, cursor = [], [], 0
    for name, parent, offset, channels in joints:
        rotation = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        translation = list(offset)
        for channel in channels:
            value = frame[cursor]
            cursor += 1
            if channel.endswith("position"):
                translation["XYZ".index(channel[0])] += value
            else:
                rotation = mul(rotation, axis_rotation(channel[0], value))
        if parent < 0:
            rotations.append(rotation)
            positions.append(translation)
        else:
            rotations.append(mul(rotations[parent], rotation))
            moved = apply(rotations[parent], translation)
            positions.append([positions[parent][k] + moved[k] for k in range(3)])
    return positions


def measure(path):
    joints, frames = parse_bvh(path)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, frame_start=1, use_fps_scale=False,
                            rotate_mode="NATIVE", axis_forward="-Z", axis_up="Y")
    armature = bpy.context.selected_objects[0]
    scene = bpy.context.scene
    worst, worst_at, total, count = 0.0, None, 0.0, 0
    for f, frame in enumerate(frames):
        scene.frame_set(f + 1)
        reference = reference_positions(joints, frame)
        for j, (name, _, _, _) in enumerate(joints):
            bone = armature.pose.bones.get(name)
            if bone is None:
                continue
            head = armature.matrix_world @ bone.head
            # Blender's Z-up world from the BVH's Y-up: (x, y, z) -> (x, -z, y).
            x, y, z = reference[j]
            error = (head - Vector((x, -z, y))).length
            total += error
            count += 1
            if error > worst:
                worst, worst_at = error, (f + 1, name)
    print(f"blender-bvh {path}: {len(frames)} frames, {len(joints)} joints, largest error "
          f"{worst:.3e} units (frame {worst_at[0] if worst_at else '-'}, joint "
          f"{worst_at[1] if worst_at else '-'}), mean {total / max(count, 1):.3e}")


for file in sys.argv[sys.argv.index("--") + 1:]:
    measure(file)
