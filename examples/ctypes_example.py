#!/usr/bin/env python3
"""Calls skelfit's C ABI from Python with ctypes (standard library only, no numpy).

    python3 examples/ctypes_example.py [build/libskelfit.so] [MESH.obj]

Loads the shared library (`make shared` builds it), reads the mesh (default: build/demo_human.obj, which
`make run` writes, else a built-in figure made of closed tubes), fits the skeleton and prints the joints in
the .joints format: "name x y z parent", lines starting with # are comments. Exit status 0 on success.
"""
import ctypes
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
JOINT_COUNT = 46  # SKELFIT_JOINT_COUNT
ALLOCATE = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t)
DEALLOCATE = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
Vec3 = ctypes.c_float * 3


# The structs of skelfit.hpp, field for field (tests/test_ctypes.py checks these layouts).
class Joint(ctypes.Structure):
	_fields_ = [("id", ctypes.c_int32), ("parent", ctypes.c_int32), ("position", Vec3), ("confidence", ctypes.c_float),
	            ("flags", ctypes.c_uint32), ("reserved", ctypes.c_uint32)]


class Allocator(ctypes.Structure):
	_fields_ = [("allocate", ALLOCATE), ("deallocate", DEALLOCATE), ("user_data", ctypes.c_void_p)]


class Options(ctypes.Structure):
	_fields_ = [("struct_size", ctypes.c_uint32), ("flags", ctypes.c_uint32), ("up", Vec3), ("front", Vec3),
	            ("allocator", Allocator)]


class Frame(ctypes.Structure):
	_fields_ = [("origin", Vec3), ("up", Vec3), ("front", Vec3), ("left", Vec3), ("height", ctypes.c_float),
	            ("up_cue", ctypes.c_uint32), ("front_cue", ctypes.c_uint32), ("reserved", ctypes.c_uint32)]


class Report(ctypes.Structure):
	# Only the fields this example reads are named; the rest is kept as opaque bytes of the right size.
	_fields_ = [("struct_size", ctypes.c_uint32), ("status", ctypes.c_int32), ("failed_stage", ctypes.c_int32),
	            ("warnings", ctypes.c_uint32), ("stages_done", ctypes.c_uint32), ("message", ctypes.c_char * 124),
	            ("input_vertices", ctypes.c_uint32), ("input_triangles", ctypes.c_uint32),
	            ("prepare_rest", ctypes.c_uint32 * 6), ("bbox_min", Vec3), ("bbox_max", Vec3), ("frame", Frame),
	            ("rest", ctypes.c_uint8 * 7416)]


def load_library(path):
	lib = ctypes.CDLL(os.path.abspath(path))
	lib.skelfit_status_string.restype = ctypes.c_char_p
	lib.skelfit_status_string.argtypes = [ctypes.c_int32]
	lib.skelfit_joint_name.restype = ctypes.c_char_p
	lib.skelfit_joint_name.argtypes = [ctypes.c_int32]
	lib.skelfit_version.restype = ctypes.c_uint32
	lib.skelfit_fit.restype = ctypes.c_int32
	lib.skelfit_fit.argtypes = [ctypes.POINTER(Joint), ctypes.c_uint32, ctypes.POINTER(ctypes.c_uint32),
	                            ctypes.POINTER(ctypes.c_uint32), ctypes.c_size_t, ctypes.POINTER(ctypes.c_float),
	                            ctypes.c_size_t, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_size_t,
	                            ctypes.POINTER(Options), ctypes.POINTER(Report)]
	return lib


def read_obj(path):
	"""Flat xyz floats and triangle indices from the v and f lines of an OBJ (polygons fan-triangulated)."""
	positions, indices = [], []
	with open(path, encoding="utf-8", errors="replace") as f:
		for line in f:
			parts = line.split()
			if parts and parts[0] == "v":
				positions.extend(float(x) for x in parts[1:4])
			elif parts and parts[0] == "f":
				count = len(positions) // 3
				corners = [int(p.split("/")[0]) for p in parts[1:]]
				corners = [c - 1 if c > 0 else count + c for c in corners]  # OBJ is 1-based; negatives count back
				for i in range(1, len(corners) - 1):
					indices.extend((corners[0], corners[i], corners[i + 1]))
	return positions, indices


def add_tube(positions, indices, start, end, radius_a, radius_b, segments=24, rings=12):
	"""A closed tube with elliptical sections (radius_a along x, radius_b along z) from start to end."""
	axis = [e - s for s, e in zip(start, end)]
	length = math.sqrt(sum(a * a for a in axis))
	axis = [a / length for a in axis]
	# Two directions across the axis: the x-ish one first, so that radius_a stays the body's width.
	side = [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 0.0, 1.0]
	dot = sum(s * a for s, a in zip(side, axis))
	side = [s - dot * a for s, a in zip(side, axis)]
	norm = math.sqrt(sum(s * s for s in side))
	side = [s / norm for s in side]
	depth = [axis[1] * side[2] - axis[2] * side[1], axis[2] * side[0] - axis[0] * side[2],
	         axis[0] * side[1] - axis[1] * side[0]]
	# Rings 1..rings-1 with rounded ends, then one tip vertex at each end closes the surface.
	base = len(positions) // 3
	for ring in range(1, rings):
		t = ring / rings
		centre = [s + t * (e - s) for s, e in zip(start, end)]
		taper = math.sqrt(max(0.0, 1.0 - (2.0 * t - 1.0) ** 8))
		for k in range(segments):
			angle = 2.0 * math.pi * k / segments
			u, v = radius_a * taper * math.cos(angle), radius_b * taper * math.sin(angle)
			positions.extend(c + u * a + v * b for c, a, b in zip(centre, side, depth))
	for ring in range(rings - 2):
		for k in range(segments):
			a, b = base + ring * segments + k, base + ring * segments + (k + 1) % segments
			indices.extend((a, b, b + segments, a, b + segments, a + segments))
	tips = len(positions) // 3
	positions.extend(start)
	positions.extend(end)
	last = base + (rings - 2) * segments
	for k in range(segments):
		kn = (k + 1) % segments
		indices.extend((tips, base + kn, base + k, tips + 1, last + k, last + kn))


def built_in_figure():
	"""A 1.75 m figure of overlapping closed tubes: +Y up, facing +Z, arms slightly out (A-pose)."""
	positions, indices = [], []
	for side in (1.0, -1.0):
		add_tube(positions, indices, (0.1 * side, 0.02, 0.0), (0.1 * side, 0.95, 0.0), 0.075, 0.075)
		add_tube(positions, indices, (0.1 * side, 0.02, -0.02), (0.1 * side, 0.02, 0.2), 0.04, 0.03, rings=6)
		add_tube(positions, indices, (0.19 * side, 1.44, 0.0), (0.42 * side, 0.86, 0.0), 0.045, 0.045)
	add_tube(positions, indices, (0.0, 0.85, 0.0), (0.0, 1.47, 0.0), 0.18, 0.11)
	add_tube(positions, indices, (0.0, 1.42, 0.0), (0.0, 1.58, 0.0), 0.055, 0.055, rings=4)
	add_tube(positions, indices, (0.0, 1.52, 0.0), (0.0, 1.76, 0.0), 0.09, 0.1)
	return positions, indices


def main(argv):
	lib_path = argv[1] if len(argv) > 1 else os.path.join(ROOT, "build", "libskelfit.so")
	mesh_path = argv[2] if len(argv) > 2 else os.path.join(ROOT, "build", "demo_human.obj")
	try:
		lib = load_library(lib_path)
	except OSError as error:
		sys.stderr.write("ctypes_example: %s (`make shared` builds it)\n" % error)
		return 1
	try:
		if len(argv) > 2 or os.path.isfile(mesh_path):
			positions, indices = read_obj(mesh_path)
		else:
			mesh_path = "built-in figure"
			positions, indices = built_in_figure()
	except (OSError, ValueError) as error:
		sys.stderr.write("ctypes_example: %s: %s\n" % (mesh_path, error))
		return 1

	# Caller-owned inputs and outputs: flat float xyz (stride 12 bytes), uint32 triangles, a joint array.
	position_array = (ctypes.c_float * len(positions))(*positions)
	index_array = (ctypes.c_uint32 * len(indices))(*indices)
	joints = (Joint * JOINT_COUNT)()
	joint_count = ctypes.c_uint32(0)
	options = Options(struct_size=ctypes.sizeof(Options))  # zeroed: detect up/front, malloc/free
	report = Report(struct_size=ctypes.sizeof(Report))
	status = lib.skelfit_fit(joints, JOINT_COUNT, ctypes.byref(joint_count), index_array, len(indices),
	                         position_array, len(positions) // 3, 3 * ctypes.sizeof(ctypes.c_float), None, 0,
	                         ctypes.byref(options), ctypes.byref(report))
	if status != 0:
		sys.stderr.write("skelfit: %s: %s (%s)\n" % (mesh_path, lib.skelfit_status_string(status).decode(),
		                                             report.message.decode(errors="replace")))
		return 1

	# The joints in the .joints format, with the body frame the library found as comments.
	version = lib.skelfit_version()
	frame = report.frame
	print("# skelfit %d.%d.%d, %s: %d vertices, %d triangles, warnings 0x%x" %
	      (version >> 16, (version >> 8) & 255, version & 255, mesh_path, report.input_vertices,
	       report.input_triangles, report.warnings))
	print("# up %.4f %.4f %.4f, front %.4f %.4f %.4f, height %.4f" % (tuple(frame.up) + tuple(frame.front) +
	                                                                (frame.height,)))
	for joint in joints[:joint_count.value]:
		name = lib.skelfit_joint_name(joint.id).decode()
		parent = " " + lib.skelfit_joint_name(joint.parent).decode() if joint.parent >= 0 else ""
		print("%s %.6f %.6f %.6f%s" % ((name,) + tuple(joint.position) + (parent,)))
	return 0


if __name__ == "__main__":
	sys.exit(main(sys.argv))
