// File formats for the skelfit tools: Wavefront OBJ meshes (positions and faces only), the `.joints`
// skeleton text format (DESIGN.md §5) and axis arguments. Header-only; no exceptions are thrown for bad
// input: every reader returns false and puts "file:line: message" into `error`. Numbers are read and written
// the same whatever the C locale (std::from_chars / std::to_chars); a UTF-8 byte order mark is skipped.
//
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#ifdef _WIN32
#include <io.h>
#else
#include <fcntl.h>
#include <unistd.h>
#endif

#include "skelfit.hpp"

namespace skelfit_io {

// [SECTION] Types

// The largest files the readers open: an OBJ of the library's largest mesh (SKELFIT_MAX_VERTICES vertices,
// SKELFIT_MAX_TRIANGLES triangles) fits in 8 GiB; a rough skeleton has at most SKELFIT_MAX_ROUGH_JOINTS lines.
const uint64_t max_obj_file_bytes = uint64_t(8) << 30;
const uint64_t max_joints_file_bytes = uint64_t(16) << 20;

// A triangle mesh as skelfit_fit wants it: xyz per vertex, three indices per triangle.
struct ObjMesh {
	std::vector<float> positions;  // 3 per vertex
	std::vector<uint32_t> indices; // 3 per triangle, 0-based
	size_t polygons = 0;           // `f` lines read (before fanning into triangles)
};

// One line of a `.joints` file. `parent` is empty for a joint without a parent.
struct NamedJoint {
	std::string name;
	double position[3] = {0, 0, 0};
	std::string parent;
};

// [SECTION] Low-level scanning

namespace detail {

inline bool is_space(char c) {
	return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

inline const char* skip_space(const char* p, const char* end) {
	while (p < end && is_space(*p)) p++;
	return p;
}

inline const char* skip_token(const char* p, const char* end) {
	while (p < end && !is_space(*p)) p++;
	return p;
}

// "name:line: message" (line 0 means the message is about the whole file).
inline std::string located(const char* name, size_t line, const std::string& message) {
	std::string s = name ? name : "<input>";
	if (line) s += ":" + std::to_string(line);
	return s + ": " + message;
}

// A token for an error message, quoted and cut to a readable length.
inline std::string quoted(const char* begin, const char* end) {
	size_t n = size_t(end - begin);
	std::string s = "'" + std::string(begin, n < 40 ? n : 40);
	return s + (n > 40 ? "...'" : "'");
}

// Parses a decimal number `[+-]digits[.digits][(e|E)[+-]digits]` starting at p (before end); returns the
// pointer past it, or nullptr if there is none. Up to 19 significant digits with a mantissa below 2^53 and
// a decimal exponent within +-22 take one exact multiplication or division (correctly rounded double);
// everything else goes through std::from_chars. "inf", "nan" and hex floats are not numbers
// here. The result can be infinite when the exponent is huge; callers check.
inline const char* parse_number(const char* p, const char* end, double& out) {
	static const double pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
	                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
	const char* start = p;
	bool negative = false;
	if (p < end && (*p == '+' || *p == '-')) negative = *p++ == '-';
	// Mantissa: significant digits into an integer, the decimal point as an exponent shift.
	uint64_t mantissa = 0;
	int significant = 0, shift = 0, digits = 0;
	for (; p < end && unsigned(*p - '0') < 10; p++, digits++) {
		if (mantissa == 0 && *p == '0') continue;
		if (significant < 19) mantissa = mantissa * 10 + uint64_t(*p - '0');
		else shift++;
		significant++;
	}
	if (p < end && *p == '.') {
		for (p++; p < end && unsigned(*p - '0') < 10; p++, digits++) {
			if (mantissa == 0 && *p == '0') {
				shift--;
				continue;
			}
			if (significant < 19) {
				mantissa = mantissa * 10 + uint64_t(*p - '0');
				shift--;
			}
			significant++;
		}
	}
	if (digits == 0) return nullptr;
	// Exponent, saturated far outside the double range.
	if (p < end && (*p == 'e' || *p == 'E')) {
		const char* q = p + 1;
		bool exp_negative = false;
		if (q < end && (*q == '+' || *q == '-')) exp_negative = *q++ == '-';
		if (q < end && unsigned(*q - '0') < 10) {
			int exponent = 0;
			for (; q < end && unsigned(*q - '0') < 10; q++)
				if (exponent < 100000) exponent = exponent * 10 + (*q - '0');
			shift += exp_negative ? -exponent : exponent;
			p = q;
		}
	}
	// Exact fast path, else the C library on a NUL-terminated copy.
	if (significant <= 19 && mantissa <= (uint64_t(1) << 53) && shift >= -22 && shift <= 22) {
		double value = double(mantissa);
		value = shift < 0 ? value / pow10[-shift] : value * pow10[shift];
		out = negative ? -value : value;
		return p;
	}
	if (mantissa == 0) {
		out = negative ? -0.0 : 0.0;
		return p;
	}
	// std::from_chars: correctly rounded and locale-independent (strtod reads "1.5" as 1 under a comma
	// locale). It takes no '+' and reports overflow and underflow as out of range without a value.
	const char* digits_start = start + (start < p && (*start == '+' || *start == '-'));
	double value = 0;
	std::from_chars_result r = std::from_chars(digits_start, p, value, std::chars_format::general);
	if (r.ec == std::errc::result_out_of_range)
		value = shift + (significant < 19 ? significant : 19) > 0 ? HUGE_VAL : 0.0;
	out = negative ? -value : value;
	return p;
}

// A whole token [p, end) as a finite number.
inline bool parse_finite(const char* p, const char* end, double& out) {
	const char* q = parse_number(p, end, out);
	return q == end && std::isfinite(out);
}

// Calls f(line_number, begin, end) for each line, without its '\n' or "\r\n".
template <typename F>
inline bool for_each_line(const char* text, size_t size, F&& f) {
	const char* p = text;
	const char* end = text + size;
	for (size_t line = 1; p < end; line++) {
		const char* eol = static_cast<const char*>(memchr(p, '\n', size_t(end - p)));
		if (!eol) eol = end;
		const char* e = eol;
		if (e > p && e[-1] == '\r') e--;
		if (!f(line, p, e)) return false;
		p = eol < end ? eol + 1 : end;
	}
	return true;
}

// A UTF-8 byte order mark at the start of a text, skipped: returns the text after it.
inline const char* skip_bom(const char* text, size_t& size) {
	if (size >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0) {
		size -= 3;
		return text + 3;
	}
	return text;
}

// Reads the file at `path` in blocks and calls f(line_number, begin, end) for each line as for_each_line
// does, without holding more of the file than its longest line and one block. Refused with a message: a file
// that is not a regular file (a directory, a device such as /dev/zero, a FIFO: they can be endless or block)
// and one larger than `max_bytes`. A UTF-8 byte order mark is skipped.
template <typename F>
inline bool read_lines(const char* path, uint64_t max_bytes, F&& f, std::string& error) {
	auto failed = [&](const std::string& what, int code) {
		error = located(path, 0, what + (code ? std::string(": ") + strerror(code) : std::string()));
		return false;
	};
#ifdef _WIN32
	FILE* file = fopen(path, "rb");
	if (!file) return failed("cannot open", errno);
	struct _stat64 st;
	bool stat_ok = _fstat64(_fileno(file), &st) == 0;
	int stat_error = errno;
	auto close_file = [&]() { fclose(file); };
	auto read_block = [&](char* to, size_t n) -> long long {
		size_t got = fread(to, 1, n, file);
		return got == 0 && ferror(file) ? -1 : (long long)got;
	};
#else
	// O_NONBLOCK: opening a FIFO without a writer must not hang before it is refused.
	int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
	if (fd < 0) return failed("cannot open", errno);
	struct stat st;
	bool stat_ok = fstat(fd, &st) == 0;
	int stat_error = errno;
	auto close_file = [&]() { close(fd); };
	auto read_block = [&](char* to, size_t n) -> long long {
		for (;;) {
			ssize_t got = read(fd, to, n);
			if (got >= 0 || errno != EINTR) return (long long)got;
		}
	};
#endif
	if (!stat_ok) {
		close_file();
		return failed("cannot read", stat_error);
	}
	if ((st.st_mode & S_IFMT) != S_IFREG) {
		close_file();
		return failed((st.st_mode & S_IFMT) == S_IFDIR ? "is a directory, not a file"
		                                               : "not a regular file (a device, a FIFO or a socket)",
		              0);
	}
	if (uint64_t(st.st_size) > max_bytes) {
		close_file();
		return failed("larger than the limit of " + std::to_string(max_bytes >> 20) + " MiB", 0);
	}
	// buffer[0, used) holds the start of a line not yet complete, then the block just read.
	std::vector<char> buffer(size_t(1) << 20);
	size_t used = 0, line = 1;
	uint64_t total = 0;
	bool first = true, ok = true;
	for (;;) {
		if (used == buffer.size()) buffer.resize(buffer.size() * 2); // a line longer than the buffer
		long long got = read_block(buffer.data() + used, buffer.size() - used);
		if (got < 0) {
			int code = errno;
			close_file();
			return failed("cannot read", code);
		}
		total += uint64_t(got);
		if (total > max_bytes) {
			close_file();
			return failed("larger than the limit of " + std::to_string(max_bytes >> 20) + " MiB", 0);
		}
		bool at_end = got == 0;
		used += size_t(got);
		const char* begin = buffer.data();
		const char* end = begin + used;
		if (first && (used >= 3 || at_end)) {
			size_t size = used;
			begin = skip_bom(begin, size);
			first = false;
		} else if (first) {
			continue; // fewer than 3 bytes so far: the mark may be incomplete
		}
		// Every complete line; at the end of the file also the last one without its '\n'.
		const char* p = begin;
		for (;;) {
			const char* eol = static_cast<const char*>(memchr(p, '\n', size_t(end - p)));
			if (!eol && !(at_end && p < end)) break;
			const char* e = eol ? eol : end;
			const char* line_end = e > p && e[-1] == '\r' ? e - 1 : e;
			if (!f(line++, p, line_end)) {
				ok = false;
				break;
			}
			p = eol ? eol + 1 : end;
		}
		if (!ok || at_end) break;
		used = size_t(end - p);
		memmove(buffer.data(), p, used);
	}
	close_file();
	return ok;
}

} // namespace detail

// [SECTION] OBJ

// Parses OBJ text: `v x y z [w ...]` and `f` with `v`, `v/t`, `v//n`, `v/t/n` references (1-based,
// negative = relative to the last vertex so far); polygons are fanned into triangles (v0 vi vi+1).
// Every other keyword (vt, vn, vp, o, g, s, usemtl, mtllib, l, p, ...) and `#` lines are ignored. A
// positive index may refer to a vertex defined further down; it is checked when the file has been read.
// More vertices or triangles than the library takes (SKELFIT_MAX_VERTICES, SKELFIT_MAX_TRIANGLES) are refused.
namespace detail {

// The OBJ parser over a source of lines: lines(f) calls f(line_number, begin, end) per line.
template <typename Lines>
inline bool parse_obj_lines(Lines&& lines, const char* name, ObjMesh& out, std::string& error) {
	out = ObjMesh();
	std::vector<int64_t> polygon;
	uint64_t max_index = 0; // largest positive index seen, and its first line
	size_t max_index_line = 0;
	bool ok = lines([&](size_t line, const char* p, const char* e) {
		p = skip_space(p, e);
		if (p == e || *p == '#') return true;
		const char* keyword = p;
		p = skip_token(p, e);
		size_t keyword_length = size_t(p - keyword);
		// Vertex: three finite coordinates; anything after them (w, colours) is ignored.
		if (keyword_length == 1 && keyword[0] == 'v') {
			if (out.positions.size() / 3 >= SKELFIT_MAX_VERTICES) {
				error = located(name, line, "more than " + std::to_string(SKELFIT_MAX_VERTICES) + " vertices");
				return false;
			}
			for (int k = 0; k < 3; k++) {
				p = skip_space(p, e);
				if (p == e) {
					error = located(name, line, "vertex has " + std::to_string(k) + " coordinates, needs 3");
					return false;
				}
				const char* token_end = skip_token(p, e);
				double value = 0;
				if (parse_number(p, token_end, value) != token_end) {
					error = located(name, line, "non-numeric vertex coordinate " + quoted(p, token_end));
					return false;
				}
				float coordinate = float(value);
				if (!std::isfinite(coordinate)) {
					error = located(name, line, "non-finite vertex coordinate " + quoted(p, token_end));
					return false;
				}
				out.positions.push_back(coordinate);
				p = token_end;
			}
			return true;
		}
		// Face (`fo` is its old spelling): resolve each reference's vertex index up to a `#`, then fan.
		bool face = keyword[0] == 'f' && (keyword_length == 1 || (keyword_length == 2 && keyword[1] == 'o'));
		if (face) {
			int64_t vertex_count = int64_t(out.positions.size() / 3);
			polygon.clear();
			for (p = skip_space(p, e); p < e && *p != '#'; p = skip_space(p, e)) {
				const char* token = p;
				const char* token_end = skip_token(p, e);
				bool negative = p < token_end && *p == '-';
				if (p < token_end && (*p == '-' || *p == '+')) p++;
				int64_t index = 0;
				const char* digits = p;
				for (; p < token_end && unsigned(*p - '0') < 10; p++)
					if (index <= int64_t(UINT32_MAX)) index = index * 10 + (*p - '0');
				bool well_formed = p > digits && (p == token_end || *p == '/');
				for (; well_formed && p < token_end; p++)
					well_formed = unsigned(*p - '0') < 10 || *p == '/' || *p == '-' || *p == '+';
				if (!well_formed) {
					error = located(name, line, "bad vertex reference " + quoted(token, token_end));
					return false;
				}
				if (index == 0) {
					error = located(name, line, "vertex index 0 (OBJ indices start at 1)");
					return false;
				}
				if (index > int64_t(UINT32_MAX) || (negative && index > vertex_count)) {
					error = located(name, line,
					                "vertex index " + std::string(token, size_t(p - token)).substr(0, 24) +
					                    " out of range (" + std::to_string(vertex_count) + " vertices so far)");
					return false;
				}
				if (negative) {
					polygon.push_back(vertex_count - index);
				} else {
					polygon.push_back(index - 1);
					if (uint64_t(index) > max_index) {
						max_index = uint64_t(index);
						max_index_line = line;
					}
				}
				p = token_end;
			}
			if (polygon.size() < 3) {
				std::string count = std::to_string(polygon.size());
				error = located(name, line, "face has " + count + " vertices, needs at least 3");
				return false;
			}
			if (out.indices.size() / 3 + polygon.size() - 2 > SKELFIT_MAX_TRIANGLES) {
				error = located(name, line, "more than " + std::to_string(SKELFIT_MAX_TRIANGLES) + " triangles");
				return false;
			}
			for (size_t i = 1; i + 1 < polygon.size(); i++) {
				out.indices.push_back(uint32_t(polygon[0]));
				out.indices.push_back(uint32_t(polygon[i]));
				out.indices.push_back(uint32_t(polygon[i + 1]));
			}
			out.polygons++;
			return true;
		}
		// `v1.0 ...` or `f1 2 3`: a vertex or face keyword run into its data.
		if ((keyword[0] == 'v' || keyword[0] == 'f') && keyword_length > 1 &&
		    (unsigned(keyword[1] - '0') < 10 || keyword[1] == '-' || keyword[1] == '+' || keyword[1] == '.')) {
			error = located(name, line, "cannot parse line start " + quoted(keyword, p));
			return false;
		}
		return true;
	});
	if (!ok) return false;
	// Forward references are allowed; now every index must be in range.
	uint64_t vertex_count = out.positions.size() / 3;
	if (max_index > vertex_count) {
		error = located(name, max_index_line,
		                "vertex index " + std::to_string(max_index) + " out of range (" + std::to_string(vertex_count) +
		                    " vertices)");
		return false;
	}
	return true;
}

} // namespace detail

inline bool parse_obj(const char* text, size_t size, const char* name, ObjMesh& out, std::string& error) {
	text = detail::skip_bom(text, size);
	return detail::parse_obj_lines([&](auto&& f) { return detail::for_each_line(text, size, f); }, name, out, error);
}

// Reads an OBJ file as it streams in (the file is never held whole); refuses what read_lines refuses (not a
// regular file, more than max_obj_file_bytes). Running out of memory is an error too: "out of memory reading
// PATH", with `out` emptied.
inline bool read_obj_file(const char* path, ObjMesh& out, std::string& error) {
	try {
		auto lines = [&](auto&& f) { return detail::read_lines(path, max_obj_file_bytes, f, error); };
		return detail::parse_obj_lines(lines, path, out, error);
	} catch (const std::bad_alloc&) {
		out = ObjMesh();
		error = std::string("out of memory reading ") + path;
		return false;
	}
}

// [SECTION] .joints

// One joint per line: `name x y z [parent]`; `#` starts a comment line. Names must be unique and every
// parent must name a joint of the file.
inline bool parse_joints(const char* text, size_t size, const char* name, std::vector<NamedJoint>& out,
                         std::string& error) {
	using namespace detail;
	out.clear();
	text = skip_bom(text, size);
	std::map<std::string, size_t> line_of; // joint name -> its line
	std::vector<size_t> lines;
	bool ok = for_each_line(text, size, [&](size_t line, const char* p, const char* e) {
		p = skip_space(p, e);
		if (p == e || *p == '#') return true;
		// Split into at most 6 fields (the 6th only to reject it).
		const char* field[6][2];
		int fields = 0;
		for (; p < e && fields < 6; p = skip_space(p, e)) {
			field[fields][0] = p;
			p = skip_token(p, e);
			field[fields++][1] = p;
		}
		if (fields < 4 || fields > 5) {
			error = located(name, line, "expected 'name x y z [parent]', found " + std::to_string(fields) + " fields");
			return false;
		}
		NamedJoint joint;
		joint.name.assign(field[0][0], field[0][1]);
		for (int k = 0; k < 3; k++) {
			if (!parse_finite(field[k + 1][0], field[k + 1][1], joint.position[k])) {
				error = located(name, line, "bad coordinate " + quoted(field[k + 1][0], field[k + 1][1]));
				return false;
			}
		}
		if (fields == 5) joint.parent.assign(field[4][0], field[4][1]);
		if (joint.parent == joint.name) {
			error = located(name, line, "joint '" + joint.name + "' is its own parent");
			return false;
		}
		auto inserted = line_of.emplace(joint.name, line);
		if (!inserted.second) {
			std::string first = std::to_string(inserted.first->second);
			error = located(name, line, "joint '" + joint.name + "' repeated (first on line " + first + ")");
			return false;
		}
		out.push_back(joint);
		lines.push_back(line);
		return true;
	});
	if (!ok) return false;
	// Parents may come later in the file; check them once all names are known.
	for (size_t i = 0; i < out.size(); i++) {
		if (!out[i].parent.empty() && !line_of.count(out[i].parent)) {
			error = located(name, lines[i],
			                "parent '" + out[i].parent + "' of joint '" + out[i].name + "' is not in the file");
			return false;
		}
	}
	return true;
}

// Reads a .joints file: a regular file of at most max_joints_file_bytes.
inline bool read_joints_file(const char* path, std::vector<NamedJoint>& out, std::string& error) {
	out.clear();
	std::string text;
	auto append = [&](size_t, const char* begin, const char* end) {
		text.append(begin, end);
		text += '\n';
		return true;
	};
	try {
		if (!detail::read_lines(path, max_joints_file_bytes, append, error)) return false;
		return parse_joints(text.data(), text.size(), path, out, error);
	} catch (const std::bad_alloc&) {
		out.clear();
		error = std::string("out of memory reading ") + path;
		return false;
	}
}

// v as printf("%.*g") (or "%.*f" when `fixed`) prints it in the C locale, whatever the current locale.
inline std::string number_text(double v, int precision, bool fixed = false) {
	char buffer[400]; // the longest "%.*f" of a double with a small precision
	std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), v,
	                                       fixed ? std::chars_format::fixed : std::chars_format::general, precision);
	return r.ec == std::errc() ? std::string(buffer, r.ptr) : std::string("nan");
}

// The `.joints` text of a fitted skeleton: "name x y z parent" per joint (no parent field for the root),
// coordinates with 9 significant digits so that floats read back exactly.
inline std::string format_joints(const skelfit_joint* joints, uint32_t count) {
	auto joint_name = [](int32_t id) {
		const char* n = skelfit_joint_name(id);
		return n ? std::string(n) : "joint_" + std::to_string(id);
	};
	std::string text;
	for (uint32_t i = 0; i < count; i++) {
		text += joint_name(joints[i].id);
		for (int k = 0; k < 3; k++) text += " " + number_text(double(joints[i].position[k]), 9);
		if (joints[i].parent >= 0) text += " " + joint_name(joints[i].parent);
		text += "\n";
	}
	return text;
}

// [SECTION] Axis arguments

// "+x", "-y", "z", "+Z" (a signed coordinate axis) or "a,b,c" (three finite numbers, not all zero).
inline bool parse_axis(const char* text, float out[3]) {
	if (!text) return false;
	const char* begin = detail::skip_space(text, text + strlen(text));
	const char* end = begin + strlen(begin);
	while (end > begin && detail::is_space(end[-1])) end--;
	// Signed axis letter.
	const char* p = begin;
	float sign = 1;
	if (p < end && (*p == '+' || *p == '-')) sign = *p++ == '-' ? -1.0f : 1.0f;
	if (end - p == 1) {
		int axis = (*p | 0x20) - 'x';
		if (axis < 0 || axis > 2) return false;
		out[0] = out[1] = out[2] = 0;
		out[axis] = sign;
		return true;
	}
	// Three comma-separated numbers.
	float v[3];
	p = begin;
	for (int k = 0; k < 3; k++) {
		const char* comma = p;
		while (comma < end && *comma != ',') comma++;
		if ((k < 2) != (comma < end)) return false;
		const char* a = detail::skip_space(p, comma);
		const char* b = comma;
		while (b > a && detail::is_space(b[-1])) b--;
		double value = 0;
		if (!detail::parse_finite(a, b, value) || !std::isfinite(float(value))) return false;
		v[k] = float(value);
		p = comma + 1;
	}
	if (v[0] == 0 && v[1] == 0 && v[2] == 0) return false;
	out[0] = v[0];
	out[1] = v[1];
	out[2] = v[2];
	return true;
}

} // namespace skelfit_io
