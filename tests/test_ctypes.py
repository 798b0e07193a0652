#!/usr/bin/env python3
"""Tests skelfit's C ABI from Python ctypes: struct layouts, the name/status helpers and skelfit_fit's contract.

    python3 tests/test_ctypes.py [build/libskelfit.so]

Prints doctest-style summaries and, as its last line, "N passed, M failed" (test cases); exits 1 on any failure.
Standard library only. The expected sizes and offsets are the same as the static checks in tests/c99_check.c.
"""
import ctypes
import importlib.util
import math
import os
import re
import subprocess
import sys
import traceback

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEADER = os.path.join(ROOT, "skelfit.hpp")
EXAMPLE = os.path.join(ROOT, "examples", "ctypes_example.py")

# [SECTION] Mirrors of the public structs, field for field in header order.
c_int32, c_uint32, c_uint64, c_float = ctypes.c_int32, ctypes.c_uint32, ctypes.c_uint64, ctypes.c_float
JOINT_COUNT = 46
POINT_COUNT = 16
MAX_SPINE_CONTROL_POINTS = 8
MAX_LIMB_SLICES = 64
ALLOCATE = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t)
DEALLOCATE = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)


class Joint(ctypes.Structure):
	_fields_ = [("id", c_int32), ("parent", c_int32), ("position", c_float * 3), ("confidence", c_float),
	            ("flags", c_uint32), ("reserved", c_uint32)]


class InputJoint(ctypes.Structure):
	_fields_ = [("id", c_int32), ("parent", c_int32), ("position", c_float * 3)]


class Allocator(ctypes.Structure):
	_fields_ = [("allocate", ALLOCATE), ("deallocate", DEALLOCATE), ("user_data", ctypes.c_void_p)]


class Options(ctypes.Structure):
	_fields_ = [("struct_size", c_uint32), ("flags", c_uint32), ("up", c_float * 3), ("front", c_float * 3),
	            ("allocator", Allocator)]


class Point(ctypes.Structure):
	_fields_ = [("position", c_float * 3), ("valid", c_uint32)]


class Frame(ctypes.Structure):
	_fields_ = [("origin", c_float * 3), ("up", c_float * 3), ("front", c_float * 3), ("left", c_float * 3),
	            ("height", c_float), ("up_cue", c_uint32), ("front_cue", c_uint32), ("reserved", c_uint32)]


class LimbReport(ctypes.Structure):
	_fields_ = [("slice_count", c_uint32), ("length", c_float), ("knee_or_elbow_angle_degrees", c_float),
	            ("flags", c_uint32)]


class Slice(ctypes.Structure):
	_fields_ = [("centroid", c_float * 3), ("perimeter", c_float), ("diameters", c_float * 2)]


class Report(ctypes.Structure):
	_fields_ = [
		("struct_size", c_uint32), ("status", c_int32), ("failed_stage", c_int32), ("warnings", c_uint32),
		("stages_done", c_uint32), ("message", ctypes.c_char * 124),
		("input_vertices", c_uint32), ("input_triangles", c_uint32), ("welded_vertices", c_uint32),
		("degenerate_triangles", c_uint32), ("component_count", c_uint32), ("body_component_count", c_uint32),
		("body_triangles", c_uint32), ("open_edges", c_uint32), ("bbox_min", c_float * 3), ("bbox_max", c_float * 3),
		("frame", Frame),
		("prealign", (c_float * 3) * JOINT_COUNT), ("prealign_mask", c_uint64), ("sweep_slices", c_uint32),
		("reserved0", c_uint32),
		("head_slice_count", c_uint32), ("head_stop_reason", c_uint32), ("head_max_diameter", c_float),
		("points", Point * POINT_COUNT), ("spine_control", (c_float * 3) * MAX_SPINE_CONTROL_POINTS),
		("spine_control_count", c_uint32),
		("limbs", LimbReport * 4),
		("front_votes", c_float * 4),
		("limb_slices_stored", c_uint32 * 4), ("limb_slices", (Slice * MAX_LIMB_SLICES) * 4),
		("reserved", c_uint32 * 60),
	]


class UserJoint(ctypes.Structure):
	_fields_ = [("name", ctypes.c_char_p), ("role", c_int32), ("parent", c_int32), ("position", c_float * 3)]


class NameRole(ctypes.Structure):
	_fields_ = [("name", ctypes.c_char_p), ("role", c_int32)]


class AdaptedJoint(ctypes.Structure):
	_fields_ = [("position", c_float * 3), ("role", c_int32), ("confidence", c_float), ("flags", c_uint32),
	            ("anchor", c_int32), ("reserved", c_uint32)]


class AdaptOptions(ctypes.Structure):
	_fields_ = [("struct_size", c_uint32), ("flags", c_uint32), ("names", ctypes.POINTER(NameRole)),
	            ("name_count", ctypes.c_size_t), ("allocator", Allocator), ("skeleton_up", c_float * 3),
	            ("mesh_up", c_float * 3)]


class AdaptReport(ctypes.Structure):
	_fields_ = [("struct_size", c_uint32), ("status", c_int32), ("convention", c_int32), ("role_count", c_uint32),
	            ("spine_count", c_uint32), ("rigid_count", c_uint32), ("global_count", c_uint32),
	            ("scale", c_float), ("rotation", (c_float * 3) * 3), ("translation", c_float * 3),
	            ("message", ctypes.c_char * 124), ("reserved", c_uint32 * 32)]


MIRRORS = {"skelfit_joint": Joint, "skelfit_input_joint": InputJoint, "skelfit_allocator": Allocator,
           "skelfit_options": Options, "skelfit_point": Point, "skelfit_frame": Frame,
           "skelfit_limb_report": LimbReport, "skelfit_slice": Slice, "skelfit_report": Report,
           "skelfit_user_joint": UserJoint, "skelfit_name_role": NameRole, "skelfit_adapted_joint": AdaptedJoint,
           "skelfit_adapt_options": AdaptOptions, "skelfit_adapt_report": AdaptReport}

# Sizes and offsets as in tests/c99_check.c; the pointer-holding structs only for 64-bit pointers.
LAYOUT = {
	"skelfit_joint": (32, {"id": 0, "parent": 4, "position": 8, "confidence": 20, "flags": 24, "reserved": 28}),
	"skelfit_input_joint": (20, {"id": 0, "parent": 4, "position": 8}),
	"skelfit_point": (16, {"position": 0, "valid": 12}),
	"skelfit_frame": (64, {"origin": 0, "up": 12, "front": 24, "left": 36, "height": 48, "up_cue": 52,
	                       "front_cue": 56, "reserved": 60}),
	"skelfit_limb_report": (16, {"slice_count": 0, "length": 4, "knee_or_elbow_angle_degrees": 8, "flags": 12}),
	"skelfit_slice": (24, {"centroid": 0, "perimeter": 12, "diameters": 16}),
	"skelfit_report": (7680, {
		"struct_size": 0, "status": 4, "failed_stage": 8, "warnings": 12, "stages_done": 16, "message": 20,
		"input_vertices": 144, "input_triangles": 148, "welded_vertices": 152, "degenerate_triangles": 156,
		"component_count": 160, "body_component_count": 164, "body_triangles": 168, "open_edges": 172,
		"bbox_min": 176, "bbox_max": 188, "frame": 200, "prealign": 264, "prealign_mask": 816,
		"sweep_slices": 824, "reserved0": 828, "head_slice_count": 832, "head_stop_reason": 836,
		"head_max_diameter": 840, "points": 844, "spine_control": 1100, "spine_control_count": 1196,
		"limbs": 1200, "front_votes": 1264, "limb_slices_stored": 1280, "limb_slices": 1296,
		"reserved": 7440}),
}
LAYOUT["skelfit_adapted_joint"] = (32, {"position": 0, "role": 12, "confidence": 16, "flags": 20, "anchor": 24,
                                         "reserved": 28})
LAYOUT["skelfit_adapt_report"] = (332, {"struct_size": 0, "status": 4, "convention": 8, "role_count": 12,
                                        "spine_count": 16, "rigid_count": 20, "global_count": 24, "scale": 28,
                                        "rotation": 32, "translation": 68, "message": 80, "reserved": 204})
LAYOUT_64 = {
	"skelfit_allocator": (24, {"allocate": 0, "deallocate": 8, "user_data": 16}),
	"skelfit_options": (56, {"struct_size": 0, "flags": 4, "up": 8, "front": 20, "allocator": 32}),
	"skelfit_user_joint": (32, {"name": 0, "role": 8, "parent": 12, "position": 16}),
	"skelfit_name_role": (16, {"name": 0, "role": 8}),
	"skelfit_adapt_options": (72, {"struct_size": 0, "flags": 4, "names": 8, "name_count": 16, "allocator": 24,
	                               "skeleton_up": 48, "mesh_up": 60}),
}

# [SECTION] A minimal test runner with doctest-like output.
results = {"passed": 0, "failed": 0, "skipped": 0, "asserts_passed": 0, "asserts_failed": 0}
current = {"name": "", "failed": False}
cases = []


class Skip(Exception):
	pass


def case(name):
	def register(function):
		cases.append((name, function))
		return function
	return register


def check(condition, what):
	if condition:
		results["asserts_passed"] += 1
		return True
	results["asserts_failed"] += 1
	current["failed"] = True
	print("test_ctypes.py: ERROR in \"%s\": %s" % (current["name"], what))
	return False


def check_eq(actual, expected, what):
	return check(actual == expected, "%s: got %r, expected %r" % (what, actual, expected))


def run_cases():
	for name, function in cases:
		current["name"], current["failed"] = name, False
		try:
			function()
		except Skip as reason:
			print("test_ctypes.py: skipped \"%s\": %s" % (name, reason))
			results["skipped"] += 1
			continue
		except Exception:
			current["failed"] = True
			results["asserts_failed"] += 1
			print("test_ctypes.py: ERROR in \"%s\": exception" % name)
			traceback.print_exc(file=sys.stdout)
		results["failed" if current["failed"] else "passed"] += 1
	ran = results["passed"] + results["failed"]
	asserts = results["asserts_passed"] + results["asserts_failed"]
	print("[ctypes] test cases: %d | %d passed | %d failed | %d skipped" %
	      (ran, results["passed"], results["failed"], results["skipped"]))
	print("[ctypes] assertions: %d | %d passed | %d failed |" %
	      (asserts, results["asserts_passed"], results["asserts_failed"]))
	print("%d passed, %d failed" % (results["passed"], results["failed"]))
	return 1 if results["failed"] else 0


# [SECTION] The header's text: macros, enums and struct fields.
def header_text():
	with open(HEADER, encoding="utf-8") as f:
		return re.sub(r"/\*.*?\*/", " ", f.read(), flags=re.S)


def header_macros(text):
	return {m.group(1): m.group(2) for m in re.finditer(r"^#define\s+(SKELFIT_\w+)\s+(.+?)\s*$", text, re.M)}


def header_enum(text, name):
	body = re.search(r"enum\s+%s\s*\{(.*?)\}" % name, text, re.S).group(1)
	values = {}
	for item in body.split(","):
		if item.strip():
			key, value = item.split("=")
			values[key.strip()] = int(value.strip())
	return values


def header_struct_fields(text, name):
	"""[(field name, [array dims], C element type)] of a typedef struct, in order."""
	body = re.search(r"typedef\s+struct\s+%s\s*\{(.*?)\}\s*%s\s*;" % (name, name), text, re.S).group(1)
	constants = dict(header_enum(text, "skelfit_joint_id"))
	constants.update(header_enum(text, "skelfit_point_id"))
	constants.update({k: int(v) for k, v in header_macros(text).items() if re.fullmatch(r"\d+", v)})
	fields = []
	for statement in body.split(";"):
		statement = " ".join(statement.split())
		if not statement:
			continue
		pointer = re.search(r"\(\s*\*\s*(\w+)\s*\)", statement)
		if pointer:
			fields.append((pointer.group(1), [], "function pointer"))
			continue
		m = re.fullmatch(r"(.*?)\s*\b(\w+)\s*((?:\[\s*\w+\s*\]\s*)*)", statement)
		dims = [int(d) if d.isdigit() else constants[d] for d in re.findall(r"\[\s*(\w+)\s*\]", m.group(3))]
		fields.append((m.group(2), dims, m.group(1).strip()))
	return fields


def ctypes_dims(field_type):
	dims = []
	while issubclass(field_type, ctypes.Array):
		dims.append(field_type._length_)
		field_type = field_type._type_
	return dims, field_type


# [SECTION] The library and its prototypes.
lib_path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "libskelfit.so")
lib = None
lib_error = ""


def load_library():
	global lib, lib_error
	try:
		lib = ctypes.CDLL(os.path.abspath(lib_path))
	except OSError as error:
		lib_error = str(error)
		return
	lib.skelfit_status_string.restype = ctypes.c_char_p
	lib.skelfit_status_string.argtypes = [c_int32]
	lib.skelfit_version.restype = c_uint32
	lib.skelfit_version.argtypes = []
	lib.skelfit_joint_name.restype = ctypes.c_char_p
	lib.skelfit_joint_name.argtypes = [c_int32]
	lib.skelfit_joint_parent.restype = c_int32
	lib.skelfit_joint_parent.argtypes = [c_int32]
	lib.skelfit_joint_from_name.restype = c_int32
	lib.skelfit_joint_from_name.argtypes = [ctypes.c_char_p]
	lib.skelfit_role_from_name.restype = c_int32
	lib.skelfit_role_from_name.argtypes = [ctypes.c_char_p]
	lib.skelfit_convention_name.restype = ctypes.c_char_p
	lib.skelfit_convention_name.argtypes = [c_int32]
	lib.skelfit_adapt.restype = c_int32
	lib.skelfit_adapt.argtypes = [ctypes.POINTER(AdaptedJoint), ctypes.POINTER(UserJoint), ctypes.c_size_t,
	                              ctypes.POINTER(Joint), c_uint32, ctypes.POINTER(AdaptOptions),
	                              ctypes.POINTER(AdaptReport)]
	lib.skelfit_fit.restype = c_int32
	lib.skelfit_fit.argtypes = [ctypes.POINTER(Joint), c_uint32, ctypes.POINTER(c_uint32),
	                            ctypes.POINTER(c_uint32), ctypes.c_size_t, ctypes.POINTER(c_float), ctypes.c_size_t,
	                            ctypes.c_size_t, ctypes.POINTER(InputJoint), ctypes.c_size_t,
	                            ctypes.POINTER(Options), ctypes.POINTER(Report)]


def need_library():
	if lib is None:
		raise RuntimeError("cannot load %s: %s" % (lib_path, lib_error))
	return lib


# A closed tetrahedron: passes every boundary check; each error case breaks exactly one thing.
TETRA_POSITIONS = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
TETRA_INDICES = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]
SENTINEL = 0xAB


def fit(positions=None, indices=None, index_count=None, vertex_count=None, stride=12, joints=True, capacity=None,
        joint_count=True, rough=None, options=None, report=True, buffer_joints=JOINT_COUNT, report_size=None):
	"""Calls skelfit_fit on prefilled outputs; returns (status, joints array or None, count or None, report)."""
	positions = TETRA_POSITIONS if positions is None else positions
	indices = TETRA_INDICES if indices is None else indices
	position_array = (c_float * max(len(positions), 1))(*positions) if positions is not False else None
	index_array = (c_uint32 * max(len(indices), 1))(*indices) if indices is not False else None
	joint_array = (Joint * buffer_joints)() if joints else None
	if joint_array is not None:
		ctypes.memset(joint_array, SENTINEL, ctypes.sizeof(joint_array))
	count = c_uint32(1234) if joint_count else None
	report_struct = Report() if report else None
	if report_struct is not None:
		ctypes.memset(ctypes.byref(report_struct), 0xCD, ctypes.sizeof(Report))
		report_struct.struct_size = ctypes.sizeof(Report) if report_size is None else report_size
	rough_array = (InputJoint * len(rough))(*rough) if rough else None
	status = need_library().skelfit_fit(
		joint_array, JOINT_COUNT if capacity is None else capacity, ctypes.byref(count) if count is not None else None,
		index_array, len(indices) if index_count is None else index_count, position_array,
		(len(positions) * 4 // stride if stride else 0) if vertex_count is None else vertex_count, stride,
		rough_array, len(rough) if rough else 0, ctypes.byref(options) if options is not None else None,
		ctypes.byref(report_struct) if report_struct is not None else None)
	return status, joint_array, count, report_struct


def check_failed_outputs(result, expected, capacity=JOINT_COUNT):
	"""The status, zeroed outputs (up to capacity, nothing written beyond) and the report's status."""
	status, joints, count, report = result
	check_eq(status, expected, "status")
	if joints is not None:
		raw = ctypes.string_at(joints, ctypes.sizeof(joints))
		used = capacity * ctypes.sizeof(Joint)
		check(raw[:used] == bytes(used), "joints[0..%d) are zeroed on failure" % capacity)
		check(raw[used:] == bytes([SENTINEL]) * (len(raw) - used), "joints beyond the capacity are not written")
	if count is not None:
		check_eq(count.value, 0, "*joint_count on failure")
	if report is not None:
		check_eq(report.status, expected, "report.status")
		check_eq(report.struct_size, ctypes.sizeof(Report), "report.struct_size")


def read_obj(path):
	"""Vertex positions and fan-triangulated faces of an OBJ file (v and f lines; negative indices allowed)."""
	positions, indices = [], []
	with open(path, encoding="utf-8", errors="replace") as f:
		for line in f:
			parts = line.split()
			if not parts:
				continue
			if parts[0] == "v":
				positions.extend(float(x) for x in parts[1:4])
			elif parts[0] == "f":
				count = len(positions) // 3
				corners = [int(p.split("/")[0]) for p in parts[1:]]
				corners = [c - 1 if c > 0 else count + c for c in corners]
				for i in range(1, len(corners) - 1):
					indices.extend((corners[0], corners[i], corners[i + 1]))
	return positions, indices


def demo_obj_path():
	"""The synthetic human that `make run` writes next to the library, or None."""
	path = os.path.join(os.path.dirname(os.path.abspath(lib_path)), "demo_human.obj")
	return path if os.path.isfile(path) else None


def load_example():
	sys.dont_write_bytecode = True  # no __pycache__ left in examples/
	spec = importlib.util.spec_from_file_location("ctypes_example", EXAMPLE)
	example = importlib.util.module_from_spec(spec)
	spec.loader.exec_module(example)
	return example


def demo_mesh():
	"""(positions, indices) of build/demo_human.obj, else of the example's built-in figure of closed tubes."""
	path = demo_obj_path()
	return read_obj(path) if path else load_example().built_in_figure()


# [SECTION] Layout cases.
@case("layout: ctypes sizes and offsets of every public struct equal the C99 static checks")
def _():
	layouts = dict(LAYOUT)
	if ctypes.sizeof(ctypes.c_void_p) == 8:
		layouts.update(LAYOUT_64)
	for name, (size, offsets) in layouts.items():
		mirror = MIRRORS[name]
		check_eq(ctypes.sizeof(mirror), size, "sizeof(%s)" % name)
		check_eq([f[0] for f in mirror._fields_], list(offsets), "fields of %s" % name)
		for field, offset in offsets.items():
			check_eq(getattr(mirror, field).offset, offset, "offsetof(%s, %s)" % (name, field))


@case("layout: every struct mirror has the header's field names, array sizes and element widths in order")
def _():
	text = header_text()
	widths = {"int32_t": 4, "uint32_t": 4, "uint64_t": 8, "float": 4, "char": 1, "void*": 8}
	for name, mirror in MIRRORS.items():
		declared = header_struct_fields(text, name)
		check_eq([f[0] for f in mirror._fields_], [d[0] for d in declared], "field names of %s" % name)
		for (field, field_type), (_, dims, c_type) in zip(mirror._fields_, declared):
			mirror_dims, element = ctypes_dims(field_type)
			check_eq(mirror_dims, dims, "array sizes of %s.%s" % (name, field))
			if c_type in MIRRORS:
				check(element is MIRRORS[c_type], "%s.%s is a %s" % (name, field, c_type))
			elif c_type in widths and c_type != "void*":
				check_eq(ctypes.sizeof(element), widths[c_type], "width of %s.%s (%s)" % (name, field, c_type))


# [SECTION] Helper function cases.
@case("version: skelfit_version() is the header's major/minor/patch packed as (major << 16) | (minor << 8) | patch")
def _():
	macros = header_macros(header_text())
	major, minor, patch = (int(macros["SKELFIT_VERSION_" + k]) for k in ("MAJOR", "MINOR", "PATCH"))
	check_eq(need_library().skelfit_version(), (major << 16) | (minor << 8) | patch, "skelfit_version()")


@case("status: every code of the header has its own non-empty text, unknown codes say so")
def _():
	codes = header_enum(header_text(), "skelfit_status_code")
	check_eq(sorted(codes.values()), list(range(len(codes))), "status codes are 0..N-1")
	texts = {}
	for name, code in codes.items():
		text = need_library().skelfit_status_string(code)
		check(text is not None and len(text) > 0, "skelfit_status_string(%s) is non-empty" % name)
		check(text != b"unknown status", "skelfit_status_string(%s) is not 'unknown status'" % name)
		texts[code] = text
	check_eq(len(set(texts.values())), len(codes), "distinct status strings")
	for code in (9999, len(codes), -1):
		check_eq(lib.skelfit_status_string(code), b"unknown status", "skelfit_status_string(%d)" % code)


@case("joints: name, parent and from_name agree with the header's ids for all SKELFIT_JOINT_COUNT joints")
def _():
	ids = header_enum(header_text(), "skelfit_joint_id")
	count = ids.pop("SKELFIT_JOINT_COUNT")
	unknown = ids.pop("SKELFIT_JOINT_UNKNOWN")
	check_eq(count, JOINT_COUNT, "SKELFIT_JOINT_COUNT")
	check_eq(sorted(ids.values()), list(range(count)), "joint ids are 0..COUNT-1")
	lib = need_library()
	for enumerator, joint in ids.items():
		name = lib.skelfit_joint_name(joint)
		check_eq(name, enumerator[len("SKELFIT_JOINT_"):].lower().encode(), "skelfit_joint_name(%d)" % joint)
		check_eq(lib.skelfit_joint_from_name(name), joint, "skelfit_joint_from_name(%r)" % name)
		parent = lib.skelfit_joint_parent(joint)
		if joint == ids["SKELFIT_JOINT_HUMANOID_ROOT"]:
			check_eq(parent, unknown, "parent of humanoid_root")
		else:
			check(0 <= parent < count and parent != joint, "parent of %r is another joint (%d)" % (name, parent))
	# Following parents from any joint reaches humanoid_root within COUNT steps: the skeleton is a tree.
	for joint in range(count):
		steps, at = 0, joint
		while at != unknown and steps <= count:
			at, steps = lib.skelfit_joint_parent(at), steps + 1
		check(steps <= count, "joint %d reaches the root" % joint)
	for bad in (unknown, count, 9999, -2):
		check_eq(lib.skelfit_joint_name(bad), None, "skelfit_joint_name(%d)" % bad)
		check_eq(lib.skelfit_joint_parent(bad), unknown, "skelfit_joint_parent(%d)" % bad)
	for bad in (None, b"", b"L_HIP", b"l_hip ", b"hips", b"humanoid_root_"):
		check_eq(lib.skelfit_joint_from_name(bad), unknown, "skelfit_joint_from_name(%r)" % bad)


# [SECTION] skelfit_fit boundary cases: each breaks one argument of an otherwise valid call.
@case("adapt: a Mixamo-named rig in centimetres takes the fitted joints of its roles; names decide the roles")
def _():
	lib = need_library()
	check_eq(lib.skelfit_role_from_name(b"mixamorig:LeftForeArm"), 39, "LeftForeArm is l_elbow")
	check_eq(lib.skelfit_convention_name(5), b"Mixamo", "convention 5")
	positions, indices = demo_mesh()
	status, joints, count, report = fit(positions, indices)
	check_eq(status, 0, "fit of the demo mesh")
	rig = [(b"mixamorig:Hips", -1, 0), (b"mixamorig:Spine", 0, 5), (b"mixamorig:Neck", 1, 19),
	       (b"mixamorig:Head", 2, 26), (b"mixamorig:LeftArm", 1, 38), (b"mixamorig:LeftForeArm", 4, 39),
	       (b"mixamorig:LeftHand", 5, 40), (b"mixamorig:RightArm", 1, 43), (b"mixamorig:RightForeArm", 7, 44),
	       (b"mixamorig:RightHand", 8, 45), (b"mixamorig:LeftUpLeg", 0, 28), (b"mixamorig:LeftLeg", 10, 29),
	       (b"mixamorig:LeftFoot", 11, 30), (b"mixamorig:RightUpLeg", 0, 32), (b"mixamorig:RightLeg", 13, 33),
	       (b"mixamorig:RightFoot", 14, 34)]
	user = (UserJoint * len(rig))()
	for i, (name, parent, joint) in enumerate(rig):
		user[i].name = name
		user[i].role = -2  # SKELFIT_ROLE_FROM_NAME
		user[i].parent = parent
		for k in range(3):
			user[i].position[k] = joints[joint].position[k] * 100 + (50 if k == 0 else 0)
	out = (AdaptedJoint * len(rig))()
	adapt_report = AdaptReport()
	status = lib.skelfit_adapt(out, user, len(rig), joints, JOINT_COUNT, None, ctypes.byref(adapt_report))
	check_eq(status, 0, "skelfit_adapt")
	check_eq(adapt_report.convention, 5, "Mixamo detected")
	check(abs(adapt_report.scale - 0.01) < 1e-4, "scale %g is 1/100" % adapt_report.scale)
	for i, (name, parent, joint) in enumerate(rig):
		if joint in (5,):  # Spine: on the column by its level, not a role
			check_eq(out[i].role, 64, "%s is a spine joint" % name)
			continue
		check_eq(out[i].role, joint, "role of %s" % name)
		for k in range(3):
			check(abs(out[i].position[k] - joints[joint].position[k]) < 1e-6, "%s at its fitted joint" % name)


@case("fit: a NULL joints, joint_count, indices or vertex_positions pointer gives SKELFIT_ERROR_NULL_ARGUMENT (1)")
def _():
	check_failed_outputs(fit(joints=False), 1)
	check_failed_outputs(fit(joint_count=False), 1)
	check_failed_outputs(fit(indices=False, index_count=12), 1)
	check_failed_outputs(fit(positions=False, vertex_count=4), 1)


@case("fit: a vertex stride of 8 or 14 bytes gives SKELFIT_ERROR_INVALID_STRIDE (2)")
def _():
	padded = TETRA_POSITIONS + [0.0] * 12
	check_failed_outputs(fit(positions=padded, stride=8, vertex_count=4), 2)
	check_failed_outputs(fit(positions=padded, stride=14, vertex_count=4), 2)


@case("fit: an index_count of 4 or 0 gives SKELFIT_ERROR_INVALID_INDEX_COUNT (3)")
def _():
	check_failed_outputs(fit(index_count=4), 3)
	check_failed_outputs(fit(index_count=0), 3)


@case("fit: an index equal to vertex_count gives SKELFIT_ERROR_INDEX_OUT_OF_RANGE (4)")
def _():
	indices = list(TETRA_INDICES)
	indices[5] = 4
	check_failed_outputs(fit(indices=indices), 4)
	check_failed_outputs(fit(vertex_count=3), 4)


@case("fit: a NaN or infinite coordinate in the mesh, rough skeleton or hints gives SKELFIT_ERROR_NON_FINITE (5)")
def _():
	for bad in (float("nan"), float("inf"), -float("inf")):
		positions = list(TETRA_POSITIONS)
		positions[7] = bad
		check_failed_outputs(fit(positions=positions), 5)
	rough = [InputJoint(0, -1, (c_float * 3)(0.0, float("nan"), 0.0))]
	check_failed_outputs(fit(rough=rough), 5)
	options = Options(struct_size=ctypes.sizeof(Options))
	options.up[1] = float("nan")
	check_failed_outputs(fit(options=options), 5)


@case("fit: a coordinate of +-1e9 (beyond SKELFIT_MAX_COORDINATE 1e7) gives SKELFIT_ERROR_COORDINATE_RANGE (6)")
def _():
	for bad in (1e9, -1e9):
		positions = list(TETRA_POSITIONS)
		positions[3] = bad
		check_failed_outputs(fit(positions=positions), 6)


@case("fit: joint_capacity 10 gives SKELFIT_ERROR_CAPACITY (9) and writes nothing past joints[10]")
def _():
	check_failed_outputs(fit(capacity=10), 9, capacity=10)
	check_failed_outputs(fit(capacity=JOINT_COUNT - 1), 9, capacity=JOINT_COUNT - 1)


@case("fit: options.struct_size 7 gives SKELFIT_ERROR_STRUCT_SIZE (11)")
def _():
	check_failed_outputs(fit(options=Options(struct_size=7)), 11)
	check_failed_outputs(fit(options=Options(struct_size=ctypes.sizeof(Options) + 4)), 11)


@case("fit: the report is an output: a garbage report.struct_size is overwritten, not refused")
def _():
	for garbage in (0, 5, 0xCDCDCDCD, 0xFEFEFEFE):
		check_failed_outputs(fit(stride=14, report_size=garbage), 2)


@case("fit: nonzero options.flags or a half-set allocator give SKELFIT_ERROR_INVALID_OPTIONS (12)")
def _():
	check_failed_outputs(fit(options=Options(struct_size=ctypes.sizeof(Options), flags=1)), 12)
	allocate = ALLOCATE(lambda user, size: None)
	options = Options(struct_size=ctypes.sizeof(Options))
	options.allocator.allocate = allocate
	check_failed_outputs(fit(options=options), 12)


@case("fit: an up hint parallel to the front hint gives SKELFIT_ERROR_INVALID_OPTIONS (12)")
def _():
	options = Options(struct_size=ctypes.sizeof(Options))
	options.up[1] = 1.0
	options.front[1] = -2.0
	check_failed_outputs(fit(options=options), 12)


@case("fit: a rough joint whose parent index is not an earlier joint gives SKELFIT_ERROR_INVALID_SKELETON (13)")
def _():
	root = InputJoint(0, -1, (c_float * 3)(0.0, 0.0, 0.0))
	check_failed_outputs(fit(rough=[root, InputJoint(28, 5, (c_float * 3)(0.1, 0.1, 0.1))]), 13)
	check_failed_outputs(fit(rough=[root, InputJoint(28, 1, (c_float * 3)(0.1, 0.1, 0.1))]), 13)


@case("fit: an allocator that always returns NULL gives SKELFIT_ERROR_OUT_OF_MEMORY (10)")
def _():
	calls = {"allocate": 0, "deallocate": 0}

	def allocate(user_data, size):
		calls["allocate"] += 1
		return None

	def deallocate(user_data, pointer):
		calls["deallocate"] += 1

	callbacks = (ALLOCATE(allocate), DEALLOCATE(deallocate))
	options = Options(struct_size=ctypes.sizeof(Options), allocator=Allocator(callbacks[0], callbacks[1], None))
	check_failed_outputs(fit(options=options), 10)
	check(calls["allocate"] >= 1, "the allocator was asked for memory")


# [SECTION] Success through ctypes on the synthetic human of `make run` (or the example's built-in figure).
@case("fit: the demo human fits with all joints in id order, valid and inside the padded bounding box")
def _():
	positions, indices = demo_mesh()
	status, joints, count, report = fit(positions=positions, indices=indices)
	check_eq(status, 0, "status (%s)" % report.message.decode(errors="replace"))
	check_eq(count.value, JOINT_COUNT, "*joint_count")
	check_eq((report.status, report.failed_stage), (0, 0), "report status and failed_stage")
	check_eq((report.input_vertices, report.input_triangles), (len(positions) // 3, len(indices) // 3),
	         "report input counts")
	low = [min(positions[axis::3]) for axis in range(3)]
	high = [max(positions[axis::3]) for axis in range(3)]
	pad = 0.1 * max(h - l for l, h in zip(low, high))
	for i in range(JOINT_COUNT):
		joint = joints[i]
		check_eq((joint.id, joint.parent), (i, lib.skelfit_joint_parent(i)), "joint %d id and parent" % i)
		check(joint.flags & 1, "joint %d has SKELFIT_JOINT_FLAG_VALID" % i)
		check(0.0 <= joint.confidence <= 1.0, "joint %d confidence in [0, 1]" % i)
		inside = all(math.isfinite(p) and l - pad <= p <= h + pad for p, l, h in zip(joint.position, low, high))
		check(inside, "joint %d at %s is finite and within 10%% of the bounding box" % (i, list(joint.position)))


@case("fit: a counting allocator gets back every allocation it made for the demo human")
def _():
	libc = ctypes.CDLL(None)
	libc.malloc.restype, libc.malloc.argtypes = ctypes.c_void_p, [ctypes.c_size_t]
	libc.free.restype, libc.free.argtypes = None, [ctypes.c_void_p]
	live = {}

	def allocate(user_data, size):
		pointer = libc.malloc(size)
		live[pointer] = size
		return pointer

	def deallocate(user_data, pointer):
		check(pointer in live, "deallocate gets a pointer that allocate returned")
		live.pop(pointer, None)
		libc.free(pointer)

	callbacks = (ALLOCATE(allocate), DEALLOCATE(deallocate))
	options = Options(struct_size=ctypes.sizeof(Options), allocator=Allocator(callbacks[0], callbacks[1], None))
	positions, indices = demo_mesh()
	status = fit(positions=positions, indices=indices, options=options)[0]
	check_eq(status, 0, "status")
	check_eq(len(live), 0, "allocations still live after the call")


@case("example: examples/ctypes_example.py mirrors the structs with the same sizes and prints all joints")
def _():
	example = load_example()
	for name in ("Joint", "Options", "Report"):
		check_eq(ctypes.sizeof(getattr(example, name)), ctypes.sizeof(globals()[name]), "sizeof example." + name)
	mesh = demo_obj_path()
	command = [sys.executable, EXAMPLE, os.path.abspath(lib_path)] + ([mesh] if mesh else [])
	run = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True,
	                     timeout=300)
	check_eq(run.returncode, 0, "example exit status (stderr: %s)" % run.stderr.strip())
	names = [line.split()[0] for line in run.stdout.splitlines() if line and not line.startswith("#")]
	check_eq(names, [need_library().skelfit_joint_name(i).decode() for i in range(JOINT_COUNT)],
	         "joint lines of the example")


if __name__ == "__main__":
	load_library()
	if lib is None:
		print("test_ctypes.py: cannot load %s: %s" % (lib_path, lib_error))
	sys.exit(run_cases())
