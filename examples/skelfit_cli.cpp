// skelfit: the command-line tool. Fits the anatomical skeleton to an OBJ mesh and writes it as `.joints` text.
// Contract (DESIGN.md §5): output only on success; on failure one line "skelfit: message" on stderr and an
// exit status of 2 (usage), 3 (input/output) or 4 (the fit failed). No file is truncated or removed that the
// tool did not create: outputs are written to temporary files and renamed into place when complete
// (see "Output files" below). POSIX (Linux, macOS).
//
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <string>
#include <vector>

#include "examples/bvh_io.hpp"
#include "examples/obj_io.hpp"
#include "examples/svg.hpp"
#include "skelfit.hpp"

namespace {

// Exit statuses besides 0.
const int exit_usage = 2, exit_io = 3, exit_fit = 4;

// The shortest hint vector taken, and the sine of the smallest angle between the up and front hints (1 degree).
const double min_hint_length = 1e-9, min_hint_sine = 0.0174524;

const char* const usage_text =
    "usage: skelfit MESH.obj [-s SKELETON.(joints|bvh)] [--names TABLE] [-o OUT.(joints|json|bvh)] [--svg OUT.svg]\n"
    "               [--up A] [--front A] [--report]\n"
    "       skelfit [-j N] MESH.obj... -o FOLDER [--format joints|json|bvh] [--svg FOLDER] [options]\n"
    "       skelfit -h | --help | --version\n"
    "\n"
    "Fits an anatomical H-Anim skeleton (46 joints) to the triangle mesh of a standing human and writes\n"
    "it as .joints text (\"name x y z parent\" per line) on stdout, or to the file given with -o.\n"
    "\n"
    "  -s FILE.joints  your own skeleton (\"name x y z [parent]\", any names, unit and placement): the output is\n"
    "                  that skeleton adapted to the mesh, its joints, names and order in the mesh's frame; roles\n"
    "                  come from the names (Mixamo, Unreal, Unity, Godot, VRM, CMU, Biovision, MakeHuman, Rigify,\n"
    "                  H-Anim, ...)\n"
    "  --seed          the -s skeleton stands on the mesh (its frame and unit): its joints with roles also seed\n"
    "                  the fit, as the paper's rough skeleton\n"
    "  -s FILE.bvh     a mocap skeleton: the same, from its rest pose; with -o OUT.bvh its motion is written back\n"
    "                  onto the adapted skeleton, every bone keeping its world direction in every frame\n"
    "  --names FILE    your own name -> role table for -s: \"name role\" per line, role an H-Anim joint name\n"
    "                  (l_hip, vc7, skullbase ...), spine (a spine joint of unknown level) or none\n"
    "  -o FILE.joints  write the result to FILE instead of stdout (a device or FIFO such as /dev/stdout\n"
    "                  gets .joints text; a file is replaced only when complete, a symbolic link followed)\n"
    "  -o FILE.json    write it as JSON: the joints with their parents, confidences and how each was placed,\n"
    "                  the body frame, the warnings, the characteristic points and the limbs' slices\n"
    "  --svg FILE.svg  also draw front and side views of the mesh outline, the joints, the spine and the\n"
    "                  characteristic points into FILE, to check the fit at a glance\n"
    "  --up A          body up axis hint (towards the head)\n"
    "  --front A       direction the body faces\n"
    "  --report        print what each stage found to stderr\n"
    "  -j N            batch mode: fit the meshes N at a time, each as its own run, into FOLDER/NAME.joints\n"
    "                  (--format json or bvh for NAME.json, NAME.bvh; --svg FOLDER for NAME.svg); the exit status\n"
    "                  is the worst of the runs. Several meshes without -j run one at a time\n"
    "  --version       print the version\n"
    "An axis A is +x, -x, +y, -y, +z, -z (the sign is optional) or three numbers \"0.1,0.9,0\".\n"
    "Exit status: 0 success, 2 usage error, 3 input/output error, 4 the fit failed.\n";

// Text for a one-line message: control characters (a newline in a file name, a terminal escape) as \n, \t, \r
// or \xHH.
std::string printable(const std::string& text) {
	std::string out;
	for (unsigned char c : text) {
		if (c >= 0x20 && c != 0x7f) {
			out += char(c);
		} else if (c == '\n' || c == '\t' || c == '\r') {
			out += c == '\n' ? "\\n" : c == '\t' ? "\\t" : "\\r";
		} else {
			char code[8];
			snprintf(code, sizeof(code), "\\x%02x", c);
			out += code;
		}
	}
	return out;
}

// The one failure line; returns the exit code for `return fail(...)`.
int fail(int code, const std::string& message) {
	fprintf(stderr, "skelfit: %s\n", printable(message).c_str());
	return code;
}

bool ends_with(const std::string& s, const char* suffix) {
	size_t n = strlen(suffix);
	if (s.size() < n) return false;
	for (size_t i = 0; i < n; i++)
		if ((s[s.size() - n + i] | 0x20) != suffix[i]) return false;
	return true;
}

struct Arguments {
	std::string mesh, rough, names, output, svg;
	std::vector<std::string> meshes; // several: batch mode, -o and --svg are folders
	int jobs = 1;                    // -j: fits run at once in batch mode
	bool batch = false;
	std::string format = "joints"; // --format: the batch outputs' kind
	float up[3] = {0, 0, 0}, front[3] = {0, 0, 0};
	bool report = false, help = false, version = false;
	bool seed = false; // --seed: the -s skeleton stands on the mesh and guides the fit
};

// Parses argv; on a usage error returns false with the message in `error`.
bool parse_arguments(int argc, char** argv, Arguments& args, std::string& error) {
	for (int i = 1; i < argc; i++) {
		std::string arg = argv[i];
		// "--name=value" is the same as "--name value".
		std::string inline_value;
		bool has_inline = false;
		if (arg.size() > 2 && arg[0] == '-' && arg[1] == '-' && arg.find('=') != std::string::npos) {
			inline_value = arg.substr(arg.find('=') + 1);
			arg = arg.substr(0, arg.find('='));
			has_inline = true;
		}
		auto value = [&](std::string& out) {
			if (has_inline) {
				out = inline_value;
				return true;
			}
			if (i + 1 >= argc) {
				error = "option " + arg + " needs a value (see --help)";
				return false;
			}
			out = argv[++i];
			return true;
		};
		auto axis = [&](float out[3]) {
			std::string text;
			if (!value(text)) return false;
			if (!skelfit_io::parse_axis(text.c_str(), out)) {
				error = "bad axis for " + arg + ": '" + text + "' (use +x, -y, z, ... or three numbers a,b,c)";
				return false;
			}
			return true;
		};
		bool takes_no_value =
		    arg == "-h" || arg == "--help" || arg == "--version" || arg == "--report" || arg == "--seed";
		if (has_inline && takes_no_value) {
			error = "option " + arg + " takes no value";
			return false;
		}
		if (arg == "-h" || arg == "--help") {
			args.help = true;
		} else if (arg == "--version") {
			args.version = true;
		} else if (arg == "--report") {
			args.report = true;
		} else if (arg == "-s" || arg == "--skeleton") {
			if (!value(args.rough)) return false;
		} else if (arg == "--seed") {
			args.seed = true;
		} else if (arg == "--names") {
			if (!value(args.names)) return false;
		} else if (arg == "-o" || arg == "--output") {
			if (!value(args.output)) return false;
			if (args.output.empty()) {
				error = arg + " needs a file name";
				return false;
			}
		} else if (arg == "--up") {
			if (!axis(args.up)) return false;
		} else if (arg == "--front") {
			if (!axis(args.front)) return false;
		} else if (arg == "--svg") {
			if (!value(args.svg)) return false;
			if (args.svg.empty()) {
				error = "--svg needs a file name";
				return false;
			}
		} else if (arg == "--format") {
			if (!value(args.format)) return false;
			if (args.format != "joints" && args.format != "json" && args.format != "bvh") {
				error = "--format is joints, json or bvh, not '" + args.format + "'";
				return false;
			}
		} else if (arg == "-j" || arg == "--jobs") {
			std::string text;
			if (!value(text)) return false;
			char* end = nullptr;
			long n = std::strtol(text.c_str(), &end, 10);
			if (text.empty() || *end || n < 1 || n > 256) {
				error = "-j needs a number of jobs from 1 to 256, not '" + text + "'";
				return false;
			}
			args.jobs = int(n);
			args.batch = true;
		} else if (arg.size() > 1 && arg[0] == '-') {
			error = "unknown option '" + arg + "' (see --help)";
			return false;
		} else {
			args.meshes.push_back(arg);
			args.mesh = args.meshes[0];
		}
	}
	if (args.help || args.version) return true;
	if (args.meshes.size() > 1) args.batch = true;
	// A BVH is written back only from a BVH: its channels and motion come from there.
	if (ends_with(args.output, ".bvh") && !ends_with(args.rough, ".bvh")) {
		error = "-o " + args.output + ": a .bvh output needs a BVH skeleton with its motion (-s FILE.bvh)";
		return false;
	}
	if (args.mesh.empty()) {
		error = "no mesh given (usage: skelfit MESH.obj [options], see --help)";
		return false;
	}
	if (!args.names.empty() && args.rough.empty()) {
		error = "--names needs a skeleton (-s FILE)";
		return false;
	}
	// A hint is a direction: long enough to normalise (the library refuses a length up to 1e-20), and up and
	// front at least a degree from parallel (the library refuses 0.06 degrees); an unset hint is zero and passes.
	const float* u = args.up;
	const float* f = args.front;
	double up_length = std::sqrt(double(u[0]) * u[0] + double(u[1]) * u[1] + double(u[2]) * u[2]);
	double front_length = std::sqrt(double(f[0]) * f[0] + double(f[1]) * f[1] + double(f[2]) * f[2]);
	for (int h = 0; h < 2; h++) {
		double length = h == 0 ? up_length : front_length;
		if (length > 0 && length < min_hint_length) {
			error = std::string(h == 0 ? "--up" : "--front") + " is too short to give a direction (length " +
			        skelfit_io::number_text(length, 3) + "; use e.g. +y or 0,1,0)";
			return false;
		}
	}
	double cross[3] = {double(u[1]) * f[2] - double(u[2]) * f[1], double(u[2]) * f[0] - double(u[0]) * f[2],
	                   double(u[0]) * f[1] - double(u[1]) * f[0]};
	double sine = std::sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]);
	if (up_length > 0 && front_length > 0 && sine < min_hint_sine * up_length * front_length) {
		error = "--up and --front are parallel or less than 1 degree apart (they should be about 90 degrees)";
		return false;
	}
	return true;
}

// The rough skeleton as skelfit_input_joint, ordered so that parents come before children.
bool to_input_joints(const std::vector<skelfit_io::NamedJoint>& named, const std::string& path,
                     std::vector<skelfit_input_joint>& out, std::string& error) {
	size_t n = named.size();
	std::map<std::string, long> index_of;
	for (size_t i = 0; i < n; i++) index_of[named[i].name] = long(i);
	std::vector<long> parent(n, -1);
	for (size_t i = 0; i < n; i++)
		if (!named[i].parent.empty() && index_of.count(named[i].parent)) parent[i] = index_of[named[i].parent];
	// Depth-first placement of each joint after its chain of ancestors; a chain longer than n is a cycle.
	std::vector<long> new_index(n, -1);
	out.clear();
	for (size_t start = 0; start < n; start++) {
		std::vector<size_t> chain;
		for (long j = long(start); j >= 0 && new_index[size_t(j)] < 0; j = parent[size_t(j)]) {
			chain.push_back(size_t(j));
			if (chain.size() > n) {
				error = path + ": the parents of joint '" + named[start].name + "' form a cycle";
				return false;
			}
		}
		for (size_t k = chain.size(); k-- > 0;) {
			size_t j = chain[k];
			skelfit_input_joint joint;
			joint.id = skelfit_joint_from_name(named[j].name.c_str());
			joint.parent = parent[j] < 0 ? -1 : int32_t(new_index[size_t(parent[j])]);
			for (int c = 0; c < 3; c++) joint.position[c] = float(named[j].position[c]);
			new_index[j] = long(out.size());
			out.push_back(joint);
		}
	}
	return true;
}

// The caller's skeleton for skelfit_adapt: names (pointing into `named`), parents by name, roles from the names.
void to_user_joints(const std::vector<skelfit_io::NamedJoint>& named, std::vector<skelfit_user_joint>& out) {
	std::map<std::string, int32_t> index_of;
	for (size_t i = 0; i < named.size(); i++) index_of[named[i].name] = int32_t(i);
	out.assign(named.size(), skelfit_user_joint());
	for (size_t i = 0; i < named.size(); i++) {
		skelfit_user_joint& j = out[i];
		j.name = named[i].name.c_str();
		j.role = SKELFIT_ROLE_FROM_NAME;
		j.parent = named[i].parent.empty() ? -1 : index_of[named[i].parent];
		for (int c = 0; c < 3; c++) j.position[c] = float(named[i].position[c]);
	}
}

// A BVH skeleton as named joints (its rest pose: the accumulated OFFSETs; End Sites as "<parent>_End") and as
// the user joints for skelfit_adapt, parents by index.
void bvh_skeleton(const skelfit_bvh::Bvh& motion, std::vector<skelfit_io::NamedJoint>& named,
                  std::vector<skelfit_user_joint>& user) {
	std::vector<skelfit_bvh::Vec3> rest;
	skelfit_bvh::rest_positions(motion, rest);
	named.assign(motion.joints.size(), skelfit_io::NamedJoint());
	user.assign(motion.joints.size(), skelfit_user_joint());
	for (size_t i = 0; i < motion.joints.size(); i++) {
		const skelfit_bvh::Joint& j = motion.joints[i];
		named[i].name = j.name;
		if (j.parent >= 0) named[i].parent = motion.joints[size_t(j.parent)].name;
		user[i].role = SKELFIT_ROLE_FROM_NAME;
		user[i].parent = j.parent;
		for (int c = 0; c < 3; c++) {
			named[i].position[c] = rest[i][size_t(c)];
			user[i].position[c] = float(rest[i][size_t(c)]);
		}
	}
	for (size_t i = 0; i < named.size(); i++) user[i].name = named[i].name.c_str();
}

// The role words of a --names table: H-Anim joint names, "spine", "none".
bool role_from_word(const std::string& word, int32_t& role) {
	if (word == "spine") role = SKELFIT_ROLE_SPINE;
	else if (word == "none") role = SKELFIT_ROLE_NONE;
	else role = skelfit_joint_from_name(word.c_str());
	return role != SKELFIT_JOINT_UNKNOWN || word == "none";
}

// A --names table: "name role" per line, '#' comments. The names are kept in `names` (the table points into it).
bool read_names_table(const std::string& path, std::vector<std::string>& names, std::vector<int32_t>& roles,
                      std::string& error) {
	std::vector<skelfit_io::NamedJoint> unused;
	names.clear();
	roles.clear();
	std::map<std::string, size_t> line_of;
	auto line = [&](size_t number, const char* begin, const char* end) {
		std::vector<std::string> fields;
		for (const char* p = begin; p < end;) {
			while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) p++;
			const char* start = p;
			while (p < end && *p != ' ' && *p != '\t' && *p != '\r') p++;
			if (p > start) fields.emplace_back(start, p);
		}
		if (fields.empty() || fields[0][0] == '#') return true;
		std::string where = path + ":" + std::to_string(number) + ": ";
		if (fields.size() != 2) {
			error = where + "expected 'name role', found " + std::to_string(fields.size()) + " fields";
			return false;
		}
		int32_t role = 0;
		if (!role_from_word(fields[1], role)) {
			error = where + "unknown role '" + fields[1] + "' (an H-Anim joint name such as l_hip, spine or none)";
			return false;
		}
		if (!line_of.emplace(fields[0], number).second) {
			error =
			    where + "name '" + fields[0] + "' repeated (first on line " + std::to_string(line_of[fields[0]]) + ")";
			return false;
		}
		names.push_back(fields[0]);
		roles.push_back(role);
		return true;
	};
	try {
		return skelfit_io::detail::read_lines(path.c_str(), skelfit_io::max_joints_file_bytes, line, error);
	} catch (const std::bad_alloc&) {
		error = "out of memory reading " + path;
		return false;
	}
}

// [SECTION] Output files
//
// Nothing the tool did not create is truncated or removed, whatever fails (a full disk, `ulimit -f`, a kill):
// - a regular file, new or existing, is written to a temporary file ".NAME.skelfit-XXXXXX" in its folder,
//   flushed to disk, and renamed over NAME once every output is complete; an existing file keeps its mode.
// - a symbolic link is followed: the file it leads to is replaced so and the link stays. A link that leads
//   nowhere is refused.
// - a character device or a FIFO (/dev/null, a named pipe) is written in place, and so are the tool's own
//   stdout and stderr when the path leads to them (/dev/stdout, even when that is redirected to a file).
// - a directory, a block device, a socket, and a path that is one of the inputs (also through a link) are
//   refused before anything is read.

// One output of the tool (-o or --svg) and how it is written.
struct Output {
	std::string option;  // "-o" or "--svg", for messages
	std::string path;    // as given; empty when the option is absent
	std::string target;  // the file replaced: the path, or where its symbolic links lead
	bool exists = false; // `st` describes the target
	struct stat st = {};
	int stream = -1;       // the path is the tool's stdout (1) or stderr (2): written to that descriptor
	bool in_place = false; // a character device or a FIFO: opened and written directly
	std::string temp;      // the temporary file while it exists
};

// Temporary files to remove when a signal ends the tool before they are renamed; slot 0 --svg, 1 -o.
char pending_temp[2][PATH_MAX];

extern "C" void remove_temps_and_die(int signal_number) {
	for (char* path : pending_temp)
		if (path[0]) unlink(path);
	signal(signal_number, SIG_DFL);
	raise(signal_number);
}

void set_pending(int slot, const std::string& path) {
	pending_temp[slot][0] = 0;
	if (path.size() < sizeof(pending_temp[slot])) memcpy(pending_temp[slot], path.c_str(), path.size() + 1);
}

// A file-system identity for comparing paths: "device:inode" of an existing file, else the path with its
// folder resolved.
std::string identity(const std::string& path) {
	struct stat st;
	if (stat(path.c_str(), &st) == 0) return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
	size_t slash = path.rfind('/');
	std::string folder = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
	char* resolved = realpath(folder.c_str(), nullptr);
	std::string id = std::string(resolved ? resolved : folder.c_str()) + "/" + path.substr(slash + 1);
	free(resolved);
	return id;
}

// Decides how `o.path` is written (see above); false with a message for a path that cannot be written.
bool resolve_output(Output& o, std::string& error) {
	struct stat st;
	if (lstat(o.path.c_str(), &st) != 0) {
		if (errno != ENOENT) {
			error = o.path + ": cannot open for writing: " + strerror(errno);
			return false;
		}
		o.target = o.path; // a new file
		return true;
	}
	o.target = o.path;
	bool link = S_ISLNK(st.st_mode);
	if (link && stat(o.path.c_str(), &st) != 0) {
		error = o.path + ": a symbolic link that leads nowhere (" + strerror(errno) + ")";
		return false;
	}
	o.exists = true;
	o.st = st;
	for (int fd : {STDOUT_FILENO, STDERR_FILENO}) {
		struct stat standard;
		if (fstat(fd, &standard) == 0 && standard.st_dev == st.st_dev && standard.st_ino == st.st_ino) {
			o.stream = fd;
			return true;
		}
	}
	if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
		o.in_place = true;
		return true;
	}
	if (!S_ISREG(st.st_mode)) {
		error = o.path + (S_ISDIR(st.st_mode) ? ": is a directory" : ": not a file, a character device or a FIFO");
		return false;
	}
	if (link) {
		char* resolved = realpath(o.path.c_str(), nullptr);
		if (!resolved) {
			error = o.path + ": cannot follow the symbolic link: " + strerror(errno);
			return false;
		}
		o.target = resolved;
		free(resolved);
	}
	return true;
}

// Writes all of `text` to fd; false with errno set on failure.
bool write_all(int fd, const std::string& text) {
	const char* p = text.data();
	size_t left = text.size();
	while (left > 0) {
		ssize_t n = write(fd, p, left);
		if (n < 0 && errno == EINTR) continue;
		if (n <= 0) {
			if (n == 0) errno = EIO;
			return false;
		}
		p += n;
		left -= size_t(n);
	}
	return true;
}

// Removes the output's temporary file, if it has one.
void discard(Output& o, int slot) {
	if (o.temp.empty()) return;
	unlink(o.temp.c_str());
	o.temp.clear();
	pending_temp[slot][0] = 0;
}

// Step 1 for a file: the whole text in a temporary file next to the target, on disk and closed.
bool prepare(Output& o, int slot, const std::string& text, std::string& error) {
	if (o.path.empty() || o.stream >= 0 || o.in_place) return true;
	size_t slash = o.target.rfind('/');
	std::string folder = slash == std::string::npos ? "" : o.target.substr(0, slash + 1);
	std::string base = o.target.substr(slash == std::string::npos ? 0 : slash + 1);
	std::string name = folder + "." + base.substr(0, 100) + ".skelfit-XXXXXX";
	std::vector<char> buffer(name.begin(), name.end());
	buffer.push_back(0);
	int fd = mkstemp(buffer.data());
	if (fd < 0) {
		error = o.path + ": cannot open for writing: " + strerror(errno);
		return false;
	}
	o.temp = buffer.data();
	set_pending(slot, o.temp);
	// The mode of the file replaced, or of a new file (0666 less the umask); the owner kept when allowed.
	mode_t mode = o.st.st_mode & 07777;
	if (!o.exists) {
		mode_t mask = umask(0);
		umask(mask);
		mode = 0666 & ~mask;
	}
	int code = fchmod(fd, mode) == 0 ? 0 : errno;
	if (o.exists && (o.st.st_uid != geteuid() || o.st.st_gid != getegid())) {
		int refused = fchown(fd, o.st.st_uid, o.st.st_gid); // allowed to root; otherwise the file is the caller's
		(void)refused;
	}
	if (!code && (!write_all(fd, text) || fsync(fd) != 0)) code = errno;
	if (close(fd) != 0 && !code) code = errno;
	if (code) {
		discard(o, slot);
		error = o.path + ": cannot write: " + strerror(code);
		return false;
	}
	return true;
}

// Step 2 for a device, a FIFO or a standard stream: the text written there directly.
bool write_in_place(Output& o, const std::string& text, std::string& error) {
	int fd = o.stream;
	if (fd < 0) {
		fd = open(o.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
		if (fd < 0) {
			error = o.path + ": cannot open for writing: " + strerror(errno);
			return false;
		}
	}
	int code = write_all(fd, text) ? 0 : errno;
	if (fd != o.stream && close(fd) != 0 && !code) code = errno;
	if (code) error = o.path + ": cannot write: " + strerror(code);
	return code == 0;
}

// Step 3 for a file: the temporary file renamed over the target.
bool commit(Output& o, int slot, std::string& error) {
	if (o.temp.empty()) return true;
	if (rename(o.temp.c_str(), o.target.c_str()) != 0) {
		int code = errno;
		discard(o, slot);
		error = o.path + ": cannot replace: " + strerror(code);
		return false;
	}
	o.temp.clear();
	pending_temp[slot][0] = 0;
	return true;
}

// [SECTION] --report

const char* stage_name(int32_t stage) {
	static const char* const names[SKELFIT_STAGE_COUNT] = {"none",  "validate", "prepare", "prealign", "frame",  "head",
	                                                       "torso", "spine",    "hips",    "limbs",    "joints", "map"};
	return stage >= 0 && stage < SKELFIT_STAGE_COUNT ? names[stage] : "?";
}

const char* cue_name(uint32_t cue) {
	static const char* const names[] = {"none", "hint", "rough skeleton", "loop structure",
	                                    "face", "feet", "arms",           "principal axes"};
	return cue < sizeof(names) / sizeof(names[0]) ? names[cue] : "?";
}

std::string warning_names(uint32_t warnings) {
	static const char* const names[] = {"up guessed",    "front guessed",    "open sections", "parts dropped",
	                                    "fallback used", "rough incomplete", "asymmetric",    "low resolution"};
	std::string s;
	for (uint32_t bit = 0; bit < 32; bit++) {
		if (!(warnings & (1u << bit))) continue;
		if (!s.empty()) s += ", ";
		s += bit < 8 ? names[bit] : "bit " + std::to_string(bit);
	}
	return s.empty() ? "none" : s;
}

// Names of the report's characteristic points (skelfit_point_id order) and limbs (skelfit_report.limbs order).
const char* const point_names[] = {"head centroid", "head top", "occipital", "neck",     "back",    "lumbar",
                                   "sacroiliac",    "throat",   "crotch",    "l armpit", "r armpit"};
const char* const limb_names[4] = {"left leg", "right leg", "left arm", "right arm"};

void print_vector(FILE* f, const char* label, const float* v) {
	fprintf(f, "  %-22s %10.4f %10.4f %10.4f\n", label, double(v[0]), double(v[1]), double(v[2]));
}

// A human-readable summary of everything the report holds.
void print_report(FILE* f, const skelfit_report& r, const skelfit_joint* joints, uint32_t joint_count,
                  double milliseconds) {
	fprintf(f, "skelfit report: %s, %.1f ms\n", r.status == SKELFIT_OK ? "ok" : skelfit_status_string(r.status),
	        milliseconds);
	if (r.status != SKELFIT_OK) fprintf(f, "  failed stage: %s\n", stage_name(r.failed_stage));
	if (r.message[0]) fprintf(f, "  message: %.*s\n", int(sizeof(r.message)), r.message);
	std::string done;
	for (int32_t s = 1; s < SKELFIT_STAGE_COUNT; s++)
		if (r.stages_done & (1u << s)) done += std::string(done.empty() ? "" : " ") + stage_name(s);
	fprintf(f, "  stages done: %s\n", done.empty() ? "none" : done.c_str());
	fprintf(f, "  warnings: %s\n", warning_names(r.warnings).c_str());
	// Mesh counts from the prepare stage.
	fprintf(f, "mesh: %u vertices (%u distinct), %u triangles (%u degenerate dropped)\n", r.input_vertices,
	        r.welded_vertices, r.input_triangles, r.degenerate_triangles);
	fprintf(f, "  components: %u, of them body: %u (%u triangles), open edges: %u\n", r.component_count,
	        r.body_component_count, r.body_triangles, r.open_edges);
	print_vector(f, "bbox min", r.bbox_min);
	print_vector(f, "bbox max", r.bbox_max);
	// Body frame and how each axis was decided.
	fprintf(f, "frame: height %.4f\n", double(r.frame.height));
	print_vector(f, "origin", r.frame.origin);
	print_vector(f, "up", r.frame.up);
	fprintf(f, "  %-22s %s\n", "up cue", cue_name(r.frame.up_cue));
	print_vector(f, "front", r.frame.front);
	fprintf(f, "  %-22s %s\n", "front cue", cue_name(r.frame.front_cue));
	print_vector(f, "left", r.frame.left);
	// Pre-alignment seeds.
	fprintf(f, "prealign: %u sweep slices, seeds:\n", r.sweep_slices);
	for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++)
		if (r.prealign_mask & (uint64_t(1) << j)) print_vector(f, skelfit_joint_name(j), r.prealign[j]);
	// Head, torso, spine and limbs.
	static const char* const head_stops[] = {"none", "diameter shrink", "axes turned", "sweep limit", "widened again"};
	fprintf(f, "head: %u slices, stopped by %s, max diameter %.4f\n", r.head_slice_count,
	        r.head_stop_reason < 5 ? head_stops[r.head_stop_reason] : "?", double(r.head_max_diameter));
	fprintf(f, "characteristic points:\n");
	for (size_t i = 0; i < sizeof(point_names) / sizeof(point_names[0]); i++)
		if (r.points[i].valid) print_vector(f, point_names[i], r.points[i].position);
	fprintf(f, "spine control points: %u\n", r.spine_control_count);
	for (int l = 0; l < 4; l++) {
		fprintf(f, "  %-10s %u slices, length %.4f, smallest angle %.1f deg\n", limb_names[l], r.limbs[l].slice_count,
		        double(r.limbs[l].length), double(r.limbs[l].knee_or_elbow_angle_degrees));
		// The slices themselves: centroid, perimeter, the two diameters.
		uint32_t stored = std::min<uint32_t>(r.limb_slices_stored[l], SKELFIT_MAX_LIMB_SLICES);
		for (uint32_t k = 0; k < stored; k++) {
			const skelfit_slice& s = r.limb_slices[l][k];
			fprintf(f, "    %2u %10.4f %10.4f %10.4f  perimeter %.4f  diameters %.4f %.4f\n", k, double(s.centroid[0]),
			        double(s.centroid[1]), double(s.centroid[2]), double(s.perimeter), double(s.diameters[0]),
			        double(s.diameters[1]));
		}
	}
	// The fitted joints, with how each was placed.
	if (joint_count) fprintf(f, "joints: position, confidence, how placed\n");
	static const char* const flag_names[] = {"valid", "feature", "fallback", "prealigned", "rough", "derived"};
	for (uint32_t i = 0; i < joint_count; i++) {
		const skelfit_joint& j = joints[i];
		std::string how;
		for (uint32_t bit = 1; bit < 6; bit++)
			if (j.flags & (1u << bit)) how += std::string(how.empty() ? "" : ",") + flag_names[bit];
		fprintf(f, "  %-22s %10.4f %10.4f %10.4f  %.2f  %s\n", skelfit_joint_name(j.id), double(j.position[0]),
		        double(j.position[1]), double(j.position[2]), double(j.confidence), how.empty() ? "-" : how.c_str());
	}
}

// [SECTION] -o FILE.json

// A JSON string literal.
std::string json_string(const std::string& v) {
	std::string out = "\"";
	for (unsigned char c : v) {
		if (c == '"' || c == '\\') {
			out += '\\';
			out += char(c);
		} else if (c < 0x20) {
			char buffer[8];
			snprintf(buffer, sizeof(buffer), "\\u%04x", c);
			out += buffer;
		} else {
			out += char(c);
		}
	}
	return out + "\"";
}

// A number as JSON: 9 significant digits (floats read back exactly), whatever the locale; null where it is not
// finite.
std::string json_number(double v) {
	return std::isfinite(v) ? skelfit_io::number_text(v, 9) : "null";
}

std::string json_vector(const float* v) {
	return "[" + json_number(v[0]) + ", " + json_number(v[1]) + ", " + json_number(v[2]) + "]";
}

// How a joint was placed, from its flags: the picture's classes ("feature", "fallback", "rough", "derived"), with
// the pre-aligned joints told apart from the derived ones.
const char* placed_by(uint32_t flags) {
	const char* picture_class = skelfit_svg::detail::joint_class(flags);
	if (strcmp(picture_class, "derived") != 0) return picture_class;
	if (flags & SKELFIT_JOINT_FLAG_DERIVED) return "derived";
	if (flags & SKELFIT_JOINT_FLAG_PREALIGNED) return "prealigned";
	return "unknown";
}

// The whole result as one JSON document (an object; coordinates in the mesh's units and frame).
std::string format_json(const std::string& mesh, const char* version, const skelfit_joint* joints, uint32_t joint_count,
                        const skelfit_report& r) {
	std::string j = "{\n  \"generator\": " + json_string(std::string("skelfit ") + version) +
	                ",\n  \"mesh\": " + json_string(mesh) + ",\n  \"units\": \"mesh\",\n";
	// The outcome: "ok", or the refusal with its stage and message (the joints are then empty, and what the
	// stages found before it is still here: frame, seeds, points, limbs).
	j += "  \"status\": " + json_string(r.status == SKELFIT_OK ? "ok" : skelfit_status_string(r.status));
	if (r.status != SKELFIT_OK)
		j += ", \"failed_stage\": " + json_string(stage_name(r.failed_stage)) +
		     ", \"message\": " + json_string(std::string(r.message, strnlen(r.message, sizeof(r.message))));
	j += ",\n  \"prealign\": {";
	for (int32_t k = 0, first_seed = 1; k < SKELFIT_JOINT_COUNT; k++)
		if (r.prealign_mask & (uint64_t(1) << k)) {
			j += std::string(first_seed ? "" : ", ") + json_string(skelfit_joint_name(k)) + ": " +
			     json_vector(r.prealign[k]);
			first_seed = 0;
		}
	j += "},\n";
	j += "  \"frame\": {\"origin\": " + json_vector(r.frame.origin) + ", \"up\": " + json_vector(r.frame.up) +
	     ", \"front\": " + json_vector(r.frame.front) + ", \"left\": " + json_vector(r.frame.left) +
	     ", \"height\": " + json_number(r.frame.height) + ", \"up_cue\": " + json_string(cue_name(r.frame.up_cue)) +
	     ", \"front_cue\": " + json_string(cue_name(r.frame.front_cue)) + "},\n";
	j += "  \"warnings\": [";
	std::string warnings = warning_names(r.warnings);
	if (warnings != "none") {
		size_t start = 0;
		for (size_t comma; (comma = warnings.find(", ", start)) != std::string::npos; start = comma + 2)
			j += json_string(warnings.substr(start, comma - start)) + ", ";
		j += json_string(warnings.substr(start));
	}
	j += "],\n  \"joints\": [\n";
	for (uint32_t i = 0; i < joint_count; i++) {
		const skelfit_joint& q = joints[i];
		const char* parent = q.parent >= 0 ? skelfit_joint_name(q.parent) : nullptr;
		j += "    {\"name\": " + json_string(skelfit_joint_name(q.id)) +
		     ", \"parent\": " + (parent ? json_string(parent) : std::string("null")) +
		     ", \"position\": " + json_vector(q.position) +
		     ", \"confidence\": " + json_number(std::round(double(q.confidence) * 1000) / 1000) +
		     ", \"placed\": " + json_string(placed_by(q.flags)) + "}" + (i + 1 < joint_count ? ",\n" : "\n");
	}
	j += "  ],\n  \"points\": {";
	bool first = true;
	for (int p = 0; p < SKELFIT_POINT_COUNT; p++) {
		if (!r.points[p].valid || p >= int(sizeof(point_names) / sizeof(point_names[0]))) continue;
		j += std::string(first ? "" : ", ") + json_string(point_names[p]) + ": " + json_vector(r.points[p].position);
		first = false;
	}
	j += "},\n  \"spine_control\": [";
	uint32_t controls = std::min<uint32_t>(r.spine_control_count, SKELFIT_MAX_SPINE_CONTROL_POINTS);
	for (uint32_t i = 0; i < controls; i++) j += (i ? ", " : "") + json_vector(r.spine_control[i]);
	j += "],\n  \"limbs\": [\n";
	for (int l = 0; l < 4; l++) {
		const skelfit_limb_report& limb = r.limbs[l];
		j += "    {\"name\": " + json_string(limb_names[l]) + ", \"slice_count\": " + std::to_string(limb.slice_count) +
		     ", \"length\": " + json_number(limb.length) +
		     ", \"smallest_angle_degrees\": " + json_number(limb.knee_or_elbow_angle_degrees) + ", \"slices\": [";
		uint32_t stored = std::min<uint32_t>(r.limb_slices_stored[l], SKELFIT_MAX_LIMB_SLICES);
		for (uint32_t k = 0; k < stored; k++) {
			const skelfit_slice& sl = r.limb_slices[l][k];
			j += std::string(k ? ",\n      " : "\n      ") + "{\"centroid\": " + json_vector(sl.centroid) +
			     ", \"perimeter\": " + json_number(sl.perimeter) + ", \"diameters\": [" + json_number(sl.diameters[0]) +
			     ", " + json_number(sl.diameters[1]) + "]}";
		}
		j += std::string(stored ? "\n    " : "") + "]}" + (l < 3 ? ",\n" : "\n");
	}
	return j + "  ]\n}\n";
}

// The caller's skeleton adapted (-s): what the tool writes instead of the 46 H-Anim joints.
struct Adapted {
	const std::vector<skelfit_io::NamedJoint>* skeleton = nullptr;
	std::vector<skelfit_adapted_joint> joints;
	skelfit_adapt_report report = {};
	std::string path;
	std::string bvh_text; // -o OUT.bvh: the motion retargeted onto the adapted skeleton
};

const char* role_text(int32_t role) {
	if (role == SKELFIT_ROLE_SPINE) return "spine";
	const char* name = skelfit_joint_name(role);
	return name ? name : "none";
}

const char* adapt_placed(uint32_t flags) {
	if (flags & SKELFIT_ADAPT_FLAG_ROLE) return "role";
	if (flags & SKELFIT_ADAPT_FLAG_SPINE) return "spine";
	if (flags & SKELFIT_ADAPT_FLAG_RIGID) return "rigid";
	return "global";
}

// `.joints` text of the adapted skeleton: the caller's names and parents, 9 significant digits.
std::string format_adapted_joints(const Adapted& a) {
	std::string text;
	const std::vector<skelfit_io::NamedJoint>& named = *a.skeleton;
	for (size_t i = 0; i < named.size(); i++) {
		text += named[i].name;
		for (int k = 0; k < 3; k++) text += " " + skelfit_io::number_text(double(a.joints[i].position[k]), 9);
		if (!named[i].parent.empty()) text += " " + named[i].parent;
		text += "\n";
	}
	return text;
}

std::string format_adapted_json(const std::string& mesh, const char* version, const Adapted& a,
                                const skelfit_joint* anatomy, uint32_t anatomy_count) {
	const skelfit_adapt_report& r = a.report;
	std::string j = "{\n  \"generator\": " + json_string(std::string("skelfit ") + version) +
	                ",\n  \"mesh\": " + json_string(mesh) + ",\n  \"skeleton\": " + json_string(a.path) +
	                ",\n  \"units\": \"mesh\",\n  \"status\": \"ok\",\n  \"convention\": " +
	                json_string(skelfit_convention_name(r.convention)) + ",\n  \"scale\": " + json_number(r.scale) +
	                ",\n  \"joints\": [\n";
	const std::vector<skelfit_io::NamedJoint>& named = *a.skeleton;
	for (size_t i = 0; i < named.size(); i++) {
		const skelfit_adapted_joint& q = a.joints[i];
		j += "    {\"name\": " + json_string(named[i].name) +
		     ", \"parent\": " + (named[i].parent.empty() ? std::string("null") : json_string(named[i].parent)) +
		     ", \"role\": " + json_string(role_text(q.role)) + ", \"position\": " + json_vector(q.position) +
		     ", \"confidence\": " + json_number(std::round(double(q.confidence) * 1000) / 1000) +
		     ", \"placed\": " + json_string(adapt_placed(q.flags)) + "}" + (i + 1 < named.size() ? ",\n" : "\n");
	}
	j += "  ],\n  \"anatomy\": [\n";
	for (uint32_t i = 0; i < anatomy_count; i++)
		j += "    {\"name\": " + json_string(skelfit_joint_name(anatomy[i].id)) +
		     ", \"position\": " + json_vector(anatomy[i].position) +
		     ", \"confidence\": " + json_number(std::round(double(anatomy[i].confidence) * 1000) / 1000) + "}" +
		     (i + 1 < anatomy_count ? ",\n" : "\n");
	return j + "  ]\n}\n";
}

// The second heading line of the --svg picture: mesh size and how the body frame was found.
std::string svg_subtitle(const skelfit_report& r) {
	char text[320];
	const skelfit_frame& f = r.frame;
	snprintf(text, sizeof(text),
	         "%u triangles, body height %.4g; up (%.3f, %.3f, %.3f) from %s, front (%.3f, %.3f, %.3f) from %s; "
	         "warnings: ",
	         r.input_triangles, double(f.height), double(f.up[0]), double(f.up[1]), double(f.up[2]), cue_name(f.up_cue),
	         double(f.front[0]), double(f.front[1]), double(f.front[2]), cue_name(f.front_cue));
	return text + warning_names(r.warnings);
}

} // namespace

namespace {

// Writes the outputs in three steps so that a failure leaves every existing file as it was and stdout empty:
// the files complete in their temporary files, then the devices and stdout, then the renames. After a refusal
// (`refused`) only the picture and a JSON file are written, nothing to stdout.
bool write_outputs(Output outputs[2], const Arguments& args, const skelfit_io::ObjMesh& mesh,
                   const skelfit_report& report, const skelfit_joint* joints, uint32_t joint_count, bool json,
                   bool refused, std::string& error, const Adapted* adapted = nullptr) {
	std::string svg_text;
	if (!outputs[0].path.empty()) {
		skelfit_svg::Input picture;
		picture.positions = mesh.positions.data();
		picture.vertex_count = mesh.positions.size() / 3;
		picture.indices = mesh.indices.data();
		picture.index_count = mesh.indices.size();
		picture.joints = joints;
		picture.joint_count = joint_count;
		picture.report = &report;
		picture.title = "skelfit: " + args.mesh;
		if (adapted && !refused) {
			const std::vector<skelfit_io::NamedJoint>& named = *adapted->skeleton;
			std::map<std::string, int32_t> index_of;
			for (size_t i = 0; i < named.size(); i++) index_of[named[i].name] = int32_t(i);
			for (size_t i = 0; i < named.size(); i++) {
				for (int k = 0; k < 3; k++) picture.user_positions.push_back(adapted->joints[i].position[k]);
				picture.user_parents.push_back(named[i].parent.empty() ? -1 : index_of[named[i].parent]);
				picture.user_names.push_back(named[i].name);
			}
			picture.title += " with " + adapted->path;
		}
		picture.subtitle = svg_subtitle(report);
		if (refused) {
			std::string detail(report.message, strnlen(report.message, sizeof(report.message)));
			picture.subtitle = std::string("refused (stage ") + stage_name(report.failed_stage) + "): " + detail +
			                   "; the seeds and points found before it are shown";
		}
		svg_text = skelfit_svg::render(picture).svg;
	}
	char version[32];
	snprintf(version, sizeof(version), "%d.%d.%d", SKELFIT_VERSION_MAJOR, SKELFIT_VERSION_MINOR, SKELFIT_VERSION_PATCH);
	std::string text;
	if (adapted && !refused && !adapted->bvh_text.empty()) text = adapted->bvh_text;
	else if (adapted && !refused)
		text = json ? format_adapted_json(args.mesh, version, *adapted, joints, joint_count)
		            : std::string("# skelfit ") + version + ": " + printable(adapted->path) + " (" +
		                  skelfit_convention_name(adapted->report.convention) + " names) adapted to " +
		                  printable(args.mesh) + "\n# name x y z parent (mesh units)\n" +
		                  format_adapted_joints(*adapted);
	else if (json) text = format_json(args.mesh, version, joints, joint_count, report);
	else if (!refused)
		text = std::string("# skelfit ") + version + ": H-Anim joints fitted to " + printable(args.mesh) +
		       "\n# name x y z parent (mesh units)\n" + skelfit_io::format_joints(joints, joint_count);
	Output skip; // after a refusal without JSON, -o is left alone
	Output* slots[2] = {&outputs[0], refused && !json ? &skip : &outputs[1]};
	const std::string* texts[2] = {&svg_text, &text};
	bool ok = true;
	for (int slot = 0; slot < 2 && ok; slot++) ok = prepare(*slots[slot], slot, *texts[slot], error);
	for (int slot = 0; slot < 2 && ok; slot++)
		if (slots[slot]->stream >= 0 || slots[slot]->in_place) ok = write_in_place(*slots[slot], *texts[slot], error);
	if (ok && !refused && outputs[1].path.empty() &&
	    (fwrite(text.data(), 1, text.size(), stdout) != text.size() || fflush(stdout) != 0)) {
		error = std::string("cannot write to stdout: ") + strerror(errno);
		ok = false;
	}
	for (int slot = 0; slot < 2 && ok; slot++) ok = commit(*slots[slot], slot, error);
	if (!ok)
		for (int slot = 0; slot < 2; slot++) discard(*slots[slot], slot);
	return ok;
}

// What the user can try after a refusal, from the stage that refused and whether hints were given.
std::string next_step(const skelfit_report& r, const Arguments& args) {
	bool hinted = args.up[0] != 0 || args.up[1] != 0 || args.up[2] != 0;
	std::string look = args.svg.empty() ? "; --svg OUT.svg shows what was found" : "; see the picture";
	switch (r.failed_stage) {
	case SKELFIT_STAGE_PREALIGN:
	case SKELFIT_STAGE_FRAME:
		return hinted
		           ? " (the fit needs a standing body, arms below the head" + look + ")"
		           : " (try --up and --front: the axis towards the head and the direction the face looks" + look + ")";
	default:
		return std::string(" (") + (hinted ? "" : "try --up and --front; ") +
		       "the fit needs a standing body, arms from hanging to horizontal, elbows bent at most 90 degrees" + look +
		       ")";
	}
}

int run_one(const Arguments& args, Output outputs[2]);

// [SECTION] Batch mode
//
// `skelfit -j N A.obj B.obj ... -o DIR [--svg DIR]`: every mesh fitted as a run of its own (the same options, the
// same bytes out as one at a time), into DIR/NAME.joints (NAME: the mesh's file name without .obj; the output's
// extension .json or .bvh with --format), N at once in child processes. The exit status is the worst of the runs.
int run_batch(const Arguments& args, const std::string& format, Output outputs[2]) {
	auto is_folder = [](const std::string& path) {
		struct stat st;
		return !path.empty() && stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
	};
	if (!is_folder(args.output))
		return fail(exit_usage,
		            "several meshes (or -j) need -o FOLDER, an existing folder for NAME." + format + " each");
	if (!args.svg.empty() && !is_folder(args.svg))
		return fail(exit_usage, "with several meshes --svg must be a folder");
	std::vector<std::string> stems;
	for (const std::string& m : args.meshes) {
		size_t slash = m.rfind('/');
		std::string stem = slash == std::string::npos ? m : m.substr(slash + 1);
		if (ends_with(stem, ".obj")) stem.resize(stem.size() - 4);
		if (stem.empty() || std::find(stems.begin(), stems.end(), stem) != stems.end())
			return fail(exit_usage, "two meshes would write the same output '" + stem + "." + format + "'");
		stems.push_back(stem);
	}
	fflush(stdout);
	fflush(stderr);
	int worst = 0;
	size_t next = 0, running = 0;
	while (next < args.meshes.size() || running > 0) {
		if (next < args.meshes.size() && running < size_t(args.jobs)) {
			Arguments one = args;
			one.batch = false;
			one.mesh = args.meshes[next];
			one.meshes.assign(1, one.mesh);
			one.output = args.output + "/" + stems[next] + "." + format;
			if (!args.svg.empty()) one.svg = args.svg + "/" + stems[next] + ".svg";
			pid_t child = fork();
			if (child == 0) {
				int code = run_one(one, outputs);
				fflush(stdout);
				fflush(stderr);
				_exit(code);
			}
			if (child < 0) {
				worst = std::max(worst, fail(exit_io, std::string("cannot start a job: ") + strerror(errno)));
				next = args.meshes.size();
				continue;
			}
			next++;
			running++;
			continue;
		}
		int status = 0;
		if (wait(&status) < 0) break;
		running--;
		worst = std::max(worst, WIFEXITED(status) ? WEXITSTATUS(status) : exit_io);
	}
	return worst;
}

int run(int argc, char** argv, Output outputs[2]) {
	Arguments args;
	std::string error;
	if (!parse_arguments(argc, argv, args, error)) return fail(exit_usage, error);
	if (args.help) {
		fputs(usage_text, stdout);
		return 0;
	}
	if (args.version) {
		uint32_t v = skelfit_version();
		printf("skelfit %d.%d.%d (library %u.%u.%u)\n", SKELFIT_VERSION_MAJOR, SKELFIT_VERSION_MINOR,
		       SKELFIT_VERSION_PATCH, v >> 16, (v >> 8) & 255u, v & 255u);
		return 0;
	}
	if (args.batch) return run_batch(args, args.format, outputs);
	return run_one(args, outputs);
}

int run_one(const Arguments& args, Output outputs[2]) {
	std::string error;

	// The outputs, checked before anything is read: writable kinds, the -o format, none of them an input.
	Output& svg = outputs[0];
	Output& out = outputs[1];
	svg.option = "--svg";
	svg.path = args.svg;
	out.option = "-o";
	out.path = args.output;
	for (int slot = 0; slot < 2; slot++)
		if (!outputs[slot].path.empty() && !resolve_output(outputs[slot], error)) return fail(exit_io, error);
	const std::string* inputs[2] = {&args.mesh, &args.rough};
	for (int slot = 0; slot < 2; slot++) {
		const Output& o = outputs[slot];
		if (o.path.empty() || o.stream >= 0 || o.in_place) continue;
		std::string id = identity(o.target);
		for (int i = 0; i < 2; i++)
			if (!inputs[i]->empty() && identity(*inputs[i]) == id)
				return fail(exit_usage,
				            o.option + " " + o.path + " is the input " + *inputs[i] + " (it would be replaced)");
		if (slot == 1 && !svg.path.empty() && svg.stream < 0 && !svg.in_place && identity(svg.target) == id)
			return fail(exit_usage, "-o and --svg name the same file " + o.path);
	}

	bool json = ends_with(args.output, ".json");
	if (!out.path.empty() && out.stream < 0 && !out.in_place && !json && !ends_with(args.output, ".joints") &&
	    !ends_with(args.output, ".bvh")) {
		size_t dot = args.output.rfind('.'), slash = args.output.rfind('/');
		bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
		return fail(exit_usage, "-o " + args.output + ": " +
		                            (has_extension ? "unknown extension '" + args.output.substr(dot) + "'"
		                                           : std::string("no extension")) +
		                            " (use .joints, .json, or .bvh with -s FILE.bvh)");
	}

	// Inputs: the mesh and the optional rough skeleton.
	skelfit_io::ObjMesh mesh;
	if (!skelfit_io::read_obj_file(args.mesh.c_str(), mesh, error)) return fail(exit_io, error);
	if (mesh.indices.empty()) return fail(exit_io, args.mesh + ": no faces");
	// The caller's skeleton: adapted to the mesh after the fit; placed on the mesh already, it also guides the fit.
	std::vector<skelfit_io::NamedJoint> named;
	std::vector<skelfit_user_joint> user;
	std::vector<std::string> table_names;
	std::vector<int32_t> table_roles;
	std::vector<skelfit_name_role> table;
	skelfit_bvh::Bvh motion;
	bool bvh_in = ends_with(args.rough, ".bvh");
	if (bvh_in) {
		std::vector<std::string> warnings;
		if (!skelfit_bvh::read_bvh_file(args.rough.c_str(), motion, error, &warnings)) return fail(exit_io, error);
		for (const std::string& w : warnings) fprintf(stderr, "skelfit: warning: %s\n", printable(w).c_str());
		bvh_skeleton(motion, named, user);
	} else if (!args.rough.empty()) {
		if (!skelfit_io::read_joints_file(args.rough.c_str(), named, error)) return fail(exit_io, error);
		if (named.empty()) return fail(exit_io, args.rough + ": no joints");
		std::vector<skelfit_input_joint> order_check;
		if (!to_input_joints(named, args.rough, order_check, error)) return fail(exit_io, error);
		to_user_joints(named, user);
	}
	if (!args.names.empty()) {
		if (!read_names_table(args.names, table_names, table_roles, error)) return fail(exit_io, error);
		for (size_t i = 0; i < table_names.size(); i++) table.push_back({table_names[i].c_str(), table_roles[i]});
	}

	// The fit.
	skelfit_options options = {};
	options.struct_size = sizeof(options);
	memcpy(options.up, args.up, sizeof(options.up));
	memcpy(options.front, args.front, sizeof(options.front));
	skelfit_report report = {};
	report.struct_size = sizeof(report);
	std::vector<skelfit_joint> joints(SKELFIT_JOINT_COUNT);
	uint32_t joint_count = 0;
	auto start = std::chrono::steady_clock::now();
	Adapted adapted;
	int32_t status = SKELFIT_OK, adapt_status = SKELFIT_OK;
	if (user.empty()) {
		status = skelfit_fit(joints.data(), uint32_t(joints.size()), &joint_count, mesh.indices.data(),
		                     mesh.indices.size(), mesh.positions.data(), mesh.positions.size() / 3, 3 * sizeof(float),
		                     nullptr, 0, &options, &report);
	} else {
		skelfit_adapt_options adapt_options = {};
		adapt_options.struct_size = sizeof(adapt_options);
		adapt_options.flags = args.seed ? SKELFIT_ADAPT_SEED_FIT : 0u;
		adapt_options.names = table.empty() ? nullptr : table.data();
		adapt_options.name_count = table.size();
		adapted.skeleton = &named;
		adapted.path = args.rough;
		adapted.joints.resize(user.size());
		adapt_status =
		    skelfit_fit_adapt(adapted.joints.data(), user.data(), user.size(), joints.data(), mesh.indices.data(),
		                      mesh.indices.size(), mesh.positions.data(), mesh.positions.size() / 3, 3 * sizeof(float),
		                      &options, &adapt_options, &report, &adapted.report);
		status = report.status;
		joint_count = status == SKELFIT_OK ? uint32_t(SKELFIT_JOINT_COUNT) : 0u;
	}
	double milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
	if (args.report) print_report(stderr, report, joints.data(), status == SKELFIT_OK ? joint_count : 0, milliseconds);
	if (status != SKELFIT_OK) {
		std::string message = args.mesh + ": " + skelfit_status_string(status);
		if (report.failed_stage != SKELFIT_STAGE_NONE)
			message += std::string(" (stage ") + stage_name(report.failed_stage) + ")";
		std::string detail(report.message, strnlen(report.message, sizeof(report.message)));
		if (!detail.empty()) message += ": " + detail;
		// Hints the CLI's own checks let through but the library refuses are still a usage error.
		if (status == SKELFIT_ERROR_INVALID_OPTIONS) return fail(exit_usage, message);
		if (status == SKELFIT_ERROR_NOT_HUMAN || status == SKELFIT_ERROR_FRAME ||
		    status == SKELFIT_ERROR_STAGE_FAILED) {
			message += next_step(report, args);
			// A refusal still writes the picture and the JSON, with what the stages found before it.
			if (!svg.path.empty() || json) {
				std::string write_error;
				if (!write_outputs(outputs, args, mesh, report, joints.data(), 0, json, true, write_error))
					message += " (" + write_error + ")";
			}
		}
		return fail(exit_fit, message);
	}

	if (adapt_status != SKELFIT_OK) {
		std::string detail(adapted.report.message, strnlen(adapted.report.message, sizeof(adapted.report.message)));
		return fail(exit_io, args.rough + ": cannot adapt this skeleton: " + detail);
	}
	if (bvh_in && ends_with(args.output, ".bvh")) {
		skelfit_bvh::Bvh retargeted;
		if (!skelfit_bvh::retarget_adapted(motion, adapted.joints, adapted.report, report.frame, retargeted, error))
			return fail(exit_io, args.rough + ": cannot carry the motion over: " + error);
		adapted.bvh_text = skelfit_bvh::format_bvh(retargeted);
	}

	// Output, written only now that everything has succeeded.
	if (!write_outputs(outputs, args, mesh, report, joints.data(), joint_count, json, false, error,
	                   user.empty() ? nullptr : &adapted))
		return fail(exit_io, error);
	return 0;
}

} // namespace

int main(int argc, char** argv) {
	// A write beyond `ulimit -f` fails with EFBIG and is reported, instead of SIGXFSZ ending the tool.
	signal(SIGXFSZ, SIG_IGN);
	// The signals that end the tool remove its temporary files first (a signal the caller ignores stays ignored).
	for (int signal_number : {SIGHUP, SIGINT, SIGPIPE, SIGTERM}) {
		struct sigaction action = {}, before = {};
		action.sa_handler = remove_temps_and_die;
		sigemptyset(&action.sa_mask);
		if (sigaction(signal_number, &action, &before) == 0 && before.sa_handler == SIG_IGN)
			sigaction(signal_number, &before, nullptr);
	}
	Output outputs[2];
	try {
		return run(argc, argv, outputs);
	} catch (const std::bad_alloc&) {
		for (int slot = 0; slot < 2; slot++) discard(outputs[slot], slot);
		return fail(exit_io, "out of memory");
	}
}
