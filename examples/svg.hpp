// The picture behind `skelfit --svg` (DESIGN.md §5): front and side views of a fitted mesh, side by side, for a
// person to check the fit at a glance. Both views are drawn in the body frame of the fit's report, so any input
// orientation gives an upright picture. The mesh appears as its silhouette, rasterised into a coarse occupancy
// grid (2 SVG units a cell), so the file size depends on the picture and not on the triangle count. On top:
// the bones, the joints coloured by their flags, the pre-alignment seeds, the spine control polygon and the
// characteristic points of the report, and a legend. Header-only; needs the library for joint names.
//
// Copyright (c) 2026 the skelfit authors. MIT License, see README.md.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <system_error>
#include <vector>

#include "skelfit.hpp"

namespace skelfit_svg {

// [SECTION] Types

// What to draw. Pointers stay owned by the caller; only the joints with SKELFIT_JOINT_FLAG_VALID are drawn.
struct Input {
	const float* positions = nullptr; // xyz per vertex
	size_t vertex_count = 0;
	const uint32_t* indices = nullptr; // 3 per triangle; indices >= vertex_count are skipped
	size_t index_count = 0;
	const skelfit_joint* joints = nullptr; // the fitted joints
	uint32_t joint_count = 0;
	const skelfit_report* report = nullptr; // the fit's report (frame, seeds, points, spine); required
	// The caller's own skeleton adapted to the mesh (-s), drawn over the fitted one: positions (xyz each), the
	// index of each joint's parent (-1: none) and names; empty: not drawn.
	std::vector<float> user_positions;
	std::vector<int32_t> user_parents;
	std::vector<std::string> user_names;
	std::string title;    // first heading line, e.g. the mesh's path (escaped here)
	std::string subtitle; // second heading line
};

// Occupancy of the projected triangles: row 0 at the top, cell (x, y) at cells[y * width + x].
struct Grid {
	int width = 0, height = 0;
	double cell = 0; // edge of a cell in mesh units
	std::vector<uint8_t> cells;
	bool at(int x, int y) const {
		return x >= 0 && y >= 0 && x < width && y < height && cells[size_t(y) * size_t(width) + size_t(x)] != 0;
	}
	size_t filled() const {
		size_t n = 0;
		for (uint8_t c : cells) n += c != 0;
		return n;
	}
};

// One orthographic view: a mesh point goes to body coordinates (u to the viewer's right, v up the body) and
// from there to SVG user units (y down).
struct View {
	double origin[3] = {0, 0, 0};
	double right[3] = {1, 0, 0}; // unit body axis drawn to the viewer's right
	double up[3] = {0, 1, 0};    // unit body up axis
	double u_min = 0, v_max = 0; // left and top edge of the content in body coordinates
	double left = 0, top = 0;    // where (u_min, v_max) lands in the SVG
	double scale = 1;            // SVG units per mesh unit
	Grid silhouette;             // its cell (0, 0) has its top-left corner at (left, top)
	double u(const float* p) const {
		return (p[0] - origin[0]) * right[0] + (p[1] - origin[1]) * right[1] + (p[2] - origin[2]) * right[2];
	}
	double v(const float* p) const {
		return (p[0] - origin[0]) * up[0] + (p[1] - origin[1]) * up[1] + (p[2] - origin[2]) * up[2];
	}
	double x(const float* p) const {
		return left + scale * (u(p) - u_min);
	}
	double y(const float* p) const {
		return top + scale * (v_max - v(p));
	}
};

// The SVG text and where things went. The viewBox is "0 0 width height".
struct Picture {
	std::string svg;
	double width = 0, height = 0;
	View front; // facing the person: their left on the viewer's right (u = frame.left)
	View side;  // from the person's right: their front on the viewer's right (u = frame.front)
};

// [SECTION] Layout constants, in SVG user units

namespace detail {

const double content_height = 600; // the body's extent along up
const double content_max_width = 900;
const double cell_units = 2; // silhouette grid cell
const double margin = 16, heading = 76, gap = 28, legend_width = 214;
const double front_pad = 18, side_pad = 74; // room around the figure; the side view carries point labels
const double min_panel_width = 150;

const char* const point_names[SKELFIT_POINT_COUNT] = {
    "head centroid", "head top", "occipital centre", "neck",     "back",     "lumbar",   "sacroiliac", "throat",
    "crotch",        "l armpit", "r armpit",         "point 11", "point 12", "point 13", "point 14",   "point 15"};

// [SECTION] Text helpers

// v with `decimals` decimals, whatever the C locale (std::to_chars, not printf: no "0,5" under a comma locale).
inline void number(std::string& s, double v, int decimals = 1) {
	char buffer[400];
	if (decimals == 1 && std::fabs(v) < 0.05) v = 0;
	std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), v, std::chars_format::fixed, decimals);
	s.append(buffer, r.ec == std::errc() ? r.ptr : buffer);
}

// ` name="v"` with one decimal.
inline void attribute(std::string& s, const char* name, double v) {
	s += ' ';
	s += name;
	s += "=\"";
	number(s, v);
	s += '"';
}

// Text safe inside an XML element or attribute: markup characters escaped, control characters and bytes
// that are not valid UTF-8 replaced by '?'.
inline std::string escape(const std::string& text) {
	std::string out;
	size_t n = text.size();
	for (size_t i = 0; i < n; i++) {
		unsigned char c = (unsigned char)text[i];
		if (c == '&') out += "&amp;";
		else if (c == '<') out += "&lt;";
		else if (c == '>') out += "&gt;";
		else if (c == '"') out += "&quot;";
		else if (c == '\'') out += "&apos;";
		else if (c < 0x20 || c == 0x7f) out += '?';
		else if (c < 0x80) out += char(c);
		else {
			// A multi-byte sequence: a lead byte and 1-3 continuation bytes, no overlong 2-byte forms.
			size_t extra = c >= 0xf0 && c <= 0xf4 ? 3 : c >= 0xe0 ? (c < 0xf0 ? 2 : 0) : c >= 0xc2 ? 1 : 0;
			bool ok = extra > 0 && i + extra < n;
			for (size_t k = 1; ok && k <= extra; k++) ok = i + k < n && (((unsigned char)text[i + k]) & 0xc0) == 0x80;
			if (!ok) {
				out += '?';
				continue;
			}
			out.append(text, i, extra + 1);
			i += extra;
		}
	}
	return out;
}

inline void text(std::string& s, double x, double y, const char* css_class, const std::string& content,
                 const char* anchor = nullptr) {
	s += "<text class=\"";
	s += css_class;
	s += '"';
	attribute(s, "x", x);
	attribute(s, "y", y);
	if (anchor) {
		s += " text-anchor=\"";
		s += anchor;
		s += '"';
	}
	s += '>';
	s += escape(content);
	s += "</text>\n";
}

// [SECTION] Geometry helpers

inline bool finite3(const float* p) {
	return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// a normalised into out; false (out untouched) when a is zero or not finite.
inline bool unit(const float* a, double* out) {
	double l = std::sqrt(double(a[0]) * a[0] + double(a[1]) * a[1] + double(a[2]) * a[2]);
	if (!(l > 0) || !std::isfinite(l)) return false;
	for (int k = 0; k < 3; k++) out[k] = a[k] / l;
	return true;
}

// The extent of everything drawn in one view along u (and, shared by both views, along v).
struct Extent {
	double u_min = HUGE_VAL, u_max = -HUGE_VAL, v_min = HUGE_VAL, v_max = -HUGE_VAL;
	void add(double u, double v) {
		u_min = std::min(u_min, u);
		u_max = std::max(u_max, u);
		v_min = std::min(v_min, v);
		v_max = std::max(v_max, v);
	}
	bool empty() const {
		return !(u_min <= u_max);
	}
};

// Marks the grid cells the triangle (a, b, c) covers, in grid coordinates (x right, y down, 1 per cell):
// its corners, cells along its edges at half-cell steps, and cells whose centres lie inside.
inline void fill_triangle(Grid& g, const double* a, const double* b, const double* c) {
	auto mark = [&g](double x, double y) {
		int ix = int(std::floor(x)), iy = int(std::floor(y));
		if (ix >= 0 && iy >= 0 && ix < g.width && iy < g.height) g.cells[size_t(iy) * size_t(g.width) + size_t(ix)] = 1;
	};
	double x0 = std::min({a[0], b[0], c[0]}), x1 = std::max({a[0], b[0], c[0]});
	double y0 = std::min({a[1], b[1], c[1]}), y1 = std::max({a[1], b[1], c[1]});
	mark(a[0], a[1]);
	if (std::floor(x0) == std::floor(x1) && std::floor(y0) == std::floor(y1)) return;
	mark(b[0], b[1]);
	mark(c[0], c[1]);
	// Edges, so that slivers seen edge-on leave no gaps.
	const double* corners[3] = {a, b, c};
	for (int e = 0; e < 3; e++) {
		const double* p = corners[e];
		const double* q = corners[(e + 1) % 3];
		double length = std::max(std::fabs(q[0] - p[0]), std::fabs(q[1] - p[1]));
		int steps = int(std::min(2.0 * length, 1.0e5));
		for (int k = 1; k < steps; k++) {
			double t = double(k) / steps;
			mark(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]));
		}
	}
	// Cell centres inside the triangle (either winding).
	double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
	if (area == 0) return;
	int ix0 = std::max(0, int(std::floor(x0))), ix1 = std::min(g.width - 1, int(std::floor(x1)));
	int iy0 = std::max(0, int(std::floor(y0))), iy1 = std::min(g.height - 1, int(std::floor(y1)));
	for (int iy = iy0; iy <= iy1; iy++)
		for (int ix = ix0; ix <= ix1; ix++) {
			double px = ix + 0.5, py = iy + 0.5;
			double w0 = (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
			double w1 = (c[0] - b[0]) * (py - b[1]) - (c[1] - b[1]) * (px - b[0]);
			double w2 = (a[0] - c[0]) * (py - c[1]) - (a[1] - c[1]) * (px - c[0]);
			bool inside = area > 0 ? (w0 >= 0 && w1 >= 0 && w2 >= 0) : (w0 <= 0 && w1 <= 0 && w2 <= 0);
			if (inside) g.cells[size_t(iy) * size_t(g.width) + size_t(ix)] = 1;
		}
}

// The silhouette as SVG paths in grid units: the filled cells as one run per row, then the outline as the
// merged cell edges between filled and empty cells.
inline void silhouette_paths(std::string& s, const View& view) {
	const Grid& g = view.silhouette;
	char buffer[64];
	s += "<g transform=\"translate(";
	number(s, view.left);
	s += ' ';
	number(s, view.top);
	s += ") scale(";
	number(s, view.scale * g.cell);
	s += ")\">\n<path class=\"fill\" d=\"";
	for (int y = 0; y < g.height; y++)
		for (int x = 0; x < g.width;) {
			if (!g.at(x, y)) {
				x++;
				continue;
			}
			int start = x;
			while (g.at(x, y)) x++;
			snprintf(buffer, sizeof(buffer), "M%d %dh%dv1h-%dz", start, y, x - start, x - start);
			s += buffer;
		}
	s += "\"/>\n<path class=\"outline\" d=\"";
	// Horizontal edges on the line above row y, then vertical edges on the line left of column x.
	for (int y = 0; y <= g.height; y++)
		for (int x = 0; x < g.width;) {
			if (g.at(x, y - 1) == g.at(x, y)) {
				x++;
				continue;
			}
			int start = x;
			while (x < g.width && g.at(x, y - 1) != g.at(x, y)) x++;
			snprintf(buffer, sizeof(buffer), "M%d %dh%d", start, y, x - start);
			s += buffer;
		}
	for (int x = 0; x <= g.width; x++)
		for (int y = 0; y < g.height;) {
			if (g.at(x - 1, y) == g.at(x, y)) {
				y++;
				continue;
			}
			int start = y;
			while (y < g.height && g.at(x - 1, y) != g.at(x, y)) y++;
			snprintf(buffer, sizeof(buffer), "M%d %dv%d", x, start, y - start);
			s += buffer;
		}
	s += "\"/>\n</g>\n";
}

// The CSS class, and legend text, of a joint by its flags: a fallback outranks the feature.
inline const char* joint_class(uint32_t flags) {
	if (flags & SKELFIT_JOINT_FLAG_FALLBACK) return "fallback";
	if (flags & SKELFIT_JOINT_FLAG_FEATURE) return "feature";
	if (flags & SKELFIT_JOINT_FLAG_FROM_ROUGH) return "rough";
	return "derived";
}

inline std::string joint_label(int32_t id) {
	const char* name = skelfit_joint_name(id);
	return name ? std::string(name) : "joint " + std::to_string(id);
}

// Everything drawn over the silhouette of one view.
inline void overlay(std::string& s, const Input& in, const View& view, bool label_points) {
	const skelfit_report& r = *in.report;
	const skelfit_joint* joints = in.joints;
	auto valid = [&](uint32_t i) {
		return i < in.joint_count && (joints[i].flags & SKELFIT_JOINT_FLAG_VALID) && finite3(joints[i].position);
	};
	// Pre-alignment seeds, faint and hollow.
	s += "<g class=\"seeds\">\n";
	for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++) {
		if (!(r.prealign_mask & (uint64_t(1) << j)) || !finite3(r.prealign[j])) continue;
		s += "<circle class=\"seed\"";
		attribute(s, "cx", view.x(r.prealign[j]));
		attribute(s, "cy", view.y(r.prealign[j]));
		s += " r=\"5\"><title>seed of " + joint_label(j) + "</title></circle>\n";
	}
	s += "</g>\n";
	// Bones from each joint to its parent.
	s += "<g class=\"bones\">\n";
	for (uint32_t i = 0; i < in.joint_count; i++) {
		if (!valid(i)) continue;
		int32_t parent = joints[i].parent;
		uint32_t p = uint32_t(in.joint_count);
		for (uint32_t k = 0; k < in.joint_count; k++)
			if (joints[k].id == parent) p = k;
		if (parent < 0 || !valid(p)) continue;
		s += "<line";
		attribute(s, "x1", view.x(joints[i].position));
		attribute(s, "y1", view.y(joints[i].position));
		attribute(s, "x2", view.x(joints[p].position));
		attribute(s, "y2", view.y(joints[p].position));
		s += "/>\n";
	}
	s += "</g>\n";
	// The limbs' Plumber slices: their centroids joined proximal to distal, a dot each.
	s += "<g class=\"slices\">\n";
	for (int l = 0; l < 4; l++) {
		uint32_t stored = std::min<uint32_t>(r.limb_slices_stored[l], SKELFIT_MAX_LIMB_SLICES);
		if (stored < 2) continue;
		s += "<polyline points=\"";
		for (uint32_t k = 0; k < stored; k++) {
			const float* c = r.limb_slices[l][k].centroid;
			if (!finite3(c)) continue;
			number(s, view.x(c));
			s += ',';
			number(s, view.y(c));
			s += ' ';
		}
		s += "\"/>\n";
		for (uint32_t k = 0; k < stored; k++) {
			const float* c = r.limb_slices[l][k].centroid;
			if (!finite3(c)) continue;
			s += "<circle";
			attribute(s, "cx", view.x(c));
			attribute(s, "cy", view.y(c));
			s += " r=\"1.3\"/>\n";
		}
	}
	s += "</g>\n";
	// The spine control polygon.
	uint32_t controls = std::min<uint32_t>(r.spine_control_count, SKELFIT_MAX_SPINE_CONTROL_POINTS);
	if (controls > 0) {
		s += "<g class=\"spine\">\n<polyline points=\"";
		for (uint32_t i = 0; i < controls; i++) {
			if (!finite3(r.spine_control[i])) continue;
			number(s, view.x(r.spine_control[i]));
			s += ',';
			number(s, view.y(r.spine_control[i]));
			s += ' ';
		}
		s += "\"/>\n";
		for (uint32_t i = 0; i < controls; i++) {
			if (!finite3(r.spine_control[i])) continue;
			s += "<rect";
			attribute(s, "x", view.x(r.spine_control[i]) - 2.5);
			attribute(s, "y", view.y(r.spine_control[i]) - 2.5);
			s += " width=\"5\" height=\"5\"><title>spine control point " + std::to_string(i) + "</title></rect>\n";
		}
		s += "</g>\n";
	}
	// Joints, coloured by how they were placed.
	s += "<g class=\"joints\">\n";
	for (uint32_t i = 0; i < in.joint_count; i++) {
		if (!valid(i)) continue;
		s += "<circle class=\"joint ";
		s += joint_class(joints[i].flags);
		s += '"';
		attribute(s, "cx", view.x(joints[i].position));
		attribute(s, "cy", view.y(joints[i].position));
		s += " r=\"3.2\"><title>" + joint_label(joints[i].id) + ": " + joint_class(joints[i].flags) + ", confidence ";
		number(s, double(joints[i].confidence), 2);
		s += "</title></circle>\n";
	}
	s += "</g>\n";
	// The caller's own skeleton (-s), adapted: its bones dashed, its joints as small squares.
	size_t users = in.user_positions.size() / 3;
	if (users) {
		s += "<g class=\"user\">\n";
		for (size_t i = 0; i < users && i < in.user_parents.size(); i++) {
			int32_t parent = in.user_parents[i];
			const float* a = &in.user_positions[3 * i];
			if (parent < 0 || size_t(parent) >= users || !finite3(a)) continue;
			const float* b = &in.user_positions[3 * size_t(parent)];
			if (!finite3(b)) continue;
			s += "<line";
			attribute(s, "x1", view.x(a));
			attribute(s, "y1", view.y(a));
			attribute(s, "x2", view.x(b));
			attribute(s, "y2", view.y(b));
			s += "/>\n";
		}
		for (size_t i = 0; i < users; i++) {
			const float* a = &in.user_positions[3 * i];
			if (!finite3(a)) continue;
			s += "<rect";
			attribute(s, "x", view.x(a) - 1.8);
			attribute(s, "y", view.y(a) - 1.8);
			s += " width=\"3.6\" height=\"3.6\"><title>";
			if (i < in.user_names.size()) s += escape(in.user_names[i]);
			s += "</title></rect>\n";
		}
		s += "</g>\n";
	}
	// Characteristic points as crosses, labelled away from the spine: a point behind the vertebral joint
	// nearest to its height gets its label on the left.
	auto behind_spine = [&](const float* point) {
		double best = HUGE_VAL, spine_u = 0;
		for (uint32_t i = 0; i < in.joint_count; i++) {
			if (!valid(i) || joints[i].id < SKELFIT_JOINT_SACROILIAC || joints[i].id > SKELFIT_JOINT_SKULL_TIP)
				continue;
			double d = std::fabs(view.v(joints[i].position) - view.v(point));
			if (d < best) {
				best = d;
				spine_u = view.u(joints[i].position);
			}
		}
		return best < HUGE_VAL && view.u(point) < spine_u;
	};
	std::vector<std::array<double, 3>> labels; // x, y, 1 if on the left
	s += "<g class=\"points\">\n";
	for (int p = 0; p < SKELFIT_POINT_COUNT; p++) {
		if (!r.points[p].valid || !finite3(r.points[p].position)) continue;
		double x = view.x(r.points[p].position), y = view.y(r.points[p].position);
		s += "<path d=\"M";
		number(s, x - 3);
		s += ' ';
		number(s, y - 3);
		s += "l6 6m0 -6l-6 6\"><title>";
		s += point_names[p];
		s += "</title></path>\n";
		if (!label_points) continue;
		// A label that would overlap an earlier one on the same side moves down a line (both armpits). It only
		// ever moves down: a label already a rounded line below one (9 - 1e-14 px) stays (it looped forever).
		bool behind = behind_spine(r.points[p].position);
		double label_x = behind ? x - 6 : x + 6, label_y = y + 3;
		for (bool moved = true; moved;) {
			moved = false;
			for (const std::array<double, 3>& placed : labels)
				if (placed[2] == double(behind) && std::fabs(placed[0] - label_x) < 50 &&
				    std::fabs(placed[1] - label_y) < 9 && placed[1] + 9 > label_y) {
					label_y = placed[1] + 9;
					moved = true;
				}
		}
		labels.push_back({label_x, label_y, double(behind)});
		text(s, label_x, label_y, "label", point_names[p], behind ? "end" : nullptr);
	}
	s += "</g>\n";
}

// The legend: one symbol and line per kind of mark, then how to read the views.
inline void legend(std::string& s, const Input& in, double x, double y) {
	int counts[4] = {0, 0, 0, 0};
	static const char* const classes[4] = {"feature", "fallback", "derived", "rough"};
	for (uint32_t i = 0; i < in.joint_count; i++)
		for (int c = 0; c < 4; c++)
			counts[c] += (in.joints[i].flags & SKELFIT_JOINT_FLAG_VALID) &&
			             std::string(joint_class(in.joints[i].flags)) == classes[c];
	static const char* const texts[4] = {"joint found by its feature", "joint placed by a fallback",
	                                     "joint pre-aligned or derived", "joint from the rough skeleton"};
	s += "<g class=\"legend\">\n";
	text(s, x, y, "heading", "Legend");
	double row = y + 22;
	for (int c = 0; c < 4; c++, row += 18) {
		s += "<circle class=\"joint-key ";
		s += classes[c];
		s += '"';
		attribute(s, "cx", x + 8);
		attribute(s, "cy", row - 4);
		s += " r=\"3.2\"/>\n";
		text(s, x + 22, row, "key", std::string(texts[c]) + " (" + std::to_string(counts[c]) + ")");
	}
	// Bone, seed, spine control point, characteristic point, silhouette: a glyph each, then its label.
	auto label = [&](const char* what) {
		text(s, x + 22, row, "key", what);
		row += 18;
	};
	s += "<line class=\"bone-key\"";
	attribute(s, "x1", x);
	attribute(s, "y1", row - 4);
	attribute(s, "x2", x + 16);
	attribute(s, "y2", row - 4);
	s += "/>\n";
	label("bone, child to parent");
	if (!in.user_positions.empty()) {
		s += "<g class=\"user\"><line";
		attribute(s, "x1", x);
		attribute(s, "y1", row - 4);
		attribute(s, "x2", x + 16);
		attribute(s, "y2", row - 4);
		s += "/><rect";
		attribute(s, "x", x + 6.2);
		attribute(s, "y", row - 5.8);
		s += " width=\"3.6\" height=\"3.6\"/></g>\n";
		label("your skeleton (-s), adapted");
	}
	s += "<circle class=\"seed\"";
	attribute(s, "cx", x + 8);
	attribute(s, "cy", row - 4);
	s += " r=\"5\"/>\n";
	label("pre-alignment seed");
	// A two-point polyline for a key glyph, then its mark: an element with two position attributes and the rest.
	auto segment = [&](const char* group, double y0, double y1, const char* element, const char* ax, double vx,
	                   const char* ay, double vy, const char* rest) {
		s += std::string("<g class=\"") + group + "\"><polyline points=\"";
		number(s, x + 1);
		s += ',';
		number(s, y0);
		s += ' ';
		number(s, x + 15);
		s += ',';
		number(s, y1);
		s += std::string("\"/><") + element;
		attribute(s, ax, vx);
		attribute(s, ay, vy);
		s += std::string(rest) + "/></g>\n";
	};
	segment("spine", row - 1, row - 7, "rect", "x", x + 5.5, "y", row - 6.5, " width=\"5\" height=\"5\"");
	label("spine control points");
	segment("slices", row - 4, row - 4, "circle", "cx", x + 8, "cy", row - 4, " r=\"1.3\"");
	label("limb slice centroids (Plumber)");
	s += "<g class=\"points\"><path d=\"M";
	number(s, x + 5);
	s += ' ';
	number(s, row - 7);
	s += "l6 6m0 -6l-6 6\"/></g>\n";
	label("characteristic point");
	s += "<rect class=\"fill-key\"";
	attribute(s, "x", x + 1);
	attribute(s, "y", row - 10);
	s += " width=\"14\" height=\"10\"/>\n";
	label("mesh silhouette");
	row += 10;
	static const char* const notes[] = {"Front view: facing the person,",      "their left on your right.",
	                                    "Side view: from the person's right,", "their front on your right.",
	                                    "Both in the fit's body frame.",       "Hover a mark for its name."};
	for (const char* note : notes) {
		text(s, x, row, "note", note);
		row += 14;
	}
	s += "</g>\n";
}

} // namespace detail

// [SECTION] Rendering

// The picture of a fit. in.report must be the report of a successful fit (its frame defines the views).
inline Picture render(const Input& in) {
	using namespace detail;
	Picture pic;
	const skelfit_report& r = *in.report;
	// Views: the body frame, with fallbacks for a degenerate one so that something is always drawn.
	double up[3] = {0, 1, 0}, front[3] = {0, 0, 1}, left[3] = {1, 0, 0};
	unit(r.frame.up, up);
	unit(r.frame.front, front);
	unit(r.frame.left, left);
	View* views[2] = {&pic.front, &pic.side};
	for (View* v : views)
		for (int k = 0; k < 3; k++) {
			v->origin[k] = std::isfinite(r.frame.origin[k]) ? r.frame.origin[k] : 0;
			v->up[k] = up[k];
		}
	for (int k = 0; k < 3; k++) {
		pic.front.right[k] = left[k];
		pic.side.right[k] = front[k];
	}

	// Extent of all marks: mesh corners, joints, seeds, spine control points, characteristic points.
	Extent extent[2];
	auto add = [&](const float* p) {
		if (!finite3(p)) return;
		for (int v = 0; v < 2; v++) extent[v].add(views[v]->u(p), views[v]->v(p));
	};
	for (size_t i = 0; i < in.index_count; i++)
		if (in.indices[i] < in.vertex_count) add(in.positions + 3 * size_t(in.indices[i]));
	for (uint32_t i = 0; i < in.joint_count; i++)
		if (in.joints[i].flags & SKELFIT_JOINT_FLAG_VALID) add(in.joints[i].position);
	for (size_t i = 0; i + 2 < in.user_positions.size(); i += 3) add(&in.user_positions[i]);
	for (int32_t j = 0; j < SKELFIT_JOINT_COUNT; j++)
		if (r.prealign_mask & (uint64_t(1) << j)) add(r.prealign[j]);
	for (uint32_t i = 0; i < std::min<uint32_t>(r.spine_control_count, SKELFIT_MAX_SPINE_CONTROL_POINTS); i++)
		add(r.spine_control[i]);
	for (int p = 0; p < SKELFIT_POINT_COUNT; p++)
		if (r.points[p].valid) add(r.points[p].position);
	if (extent[0].empty())
		for (int v = 0; v < 2; v++) extent[v].add(0, 0);

	// Scale: the body's height to content_height unless a view would get too wide; both views share it.
	double v_extent = std::max(extent[0].v_max - extent[0].v_min, 0.0);
	double u_extent = std::max(extent[0].u_max - extent[0].u_min, extent[1].u_max - extent[1].u_min);
	double scale = content_height / std::max(v_extent, 1e-30);
	if (u_extent * scale > content_max_width) scale = content_max_width / u_extent;
	if (!(scale > 0) || !std::isfinite(scale)) scale = 1;
	double top = margin + heading;
	double x = margin;
	const double pads[2] = {front_pad, side_pad};
	for (int v = 0; v < 2; v++) {
		View& view = *views[v];
		double width = (extent[v].u_max - extent[v].u_min) * scale;
		double panel = std::max(width + 2 * pads[v], min_panel_width);
		view.scale = scale;
		view.u_min = extent[v].u_min;
		view.v_max = extent[0].v_max;
		view.left = x + (panel - width) / 2;
		view.top = top;
		x += panel + gap;
		// The silhouette grid, covering the content.
		Grid& g = view.silhouette;
		g.cell = cell_units / scale;
		g.width = int(std::ceil(width / cell_units)) + 1;
		g.height = int(std::ceil(v_extent * scale / cell_units)) + 1;
		g.cells.assign(size_t(g.width) * size_t(g.height), 0);
	}
	// Wide enough for the heading lines too (about 0.6 em a character).
	double heading_width = 0.6 * std::max(15.0 * double(in.title.size()), 11.0 * double(in.subtitle.size()));
	pic.width = std::max(x + legend_width + margin, 2 * margin + heading_width);
	pic.height = std::max(top + v_extent * scale + margin + 24, top + 360);

	// Rasterise every triangle into both grids.
	for (size_t t = 0; t + 2 < in.index_count; t += 3) {
		const float* p[3];
		bool ok = true;
		for (int k = 0; k < 3 && ok; k++) {
			ok = in.indices[t + size_t(k)] < in.vertex_count;
			if (ok) p[k] = in.positions + 3 * size_t(in.indices[t + size_t(k)]);
			ok = ok && finite3(p[k]);
		}
		if (!ok) continue;
		for (View* view : views) {
			double corners[3][2];
			double inverse = 1 / view->silhouette.cell;
			for (int k = 0; k < 3; k++) {
				corners[k][0] = (view->u(p[k]) - view->u_min) * inverse;
				corners[k][1] = (view->v_max - view->v(p[k])) * inverse;
			}
			fill_triangle(view->silhouette, corners[0], corners[1], corners[2]);
		}
	}

	// The document: style, headings, both views, legend.
	std::string& s = pic.svg;
	s.reserve(1 << 16);
	s += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"";
	attribute(s, "width", pic.width);
	attribute(s, "height", pic.height);
	s += " viewBox=\"0 0 ";
	number(s, pic.width);
	s += ' ';
	number(s, pic.height);
	s += "\" font-family=\"sans-serif\">\n";
	s += "<style>\n"
	     ".fill{fill:#dfe5ec}.outline{fill:none;stroke:#6d7f96;stroke-width:0.55;stroke-linecap:square}\n"
	     ".fill-key{fill:#dfe5ec;stroke:#6d7f96}\n"
	     ".bones line,.bone-key{stroke:#3c3c3c;stroke-width:1.4;stroke-linecap:round}\n"
	     ".joint,.joint-key{stroke:#ffffff;stroke-width:0.8}\n"
	     ".feature{fill:#2e9e44}.fallback{fill:#f08c00}.derived{fill:#8a8a8a}.rough{fill:#3a6fd8}\n"
	     ".seed{fill:none;stroke:#9a9a9a;stroke-width:1;stroke-dasharray:2 1.5;opacity:0.8}\n"
	     ".spine polyline{fill:none;stroke:#c2185b;stroke-width:1.2}.spine rect{fill:#c2185b}\n"
	     ".points path{fill:none;stroke:#5e35b1;stroke-width:1.4}\n"
	     ".slices polyline{fill:none;stroke:#00838f;stroke-width:0.8}.slices circle{fill:#00838f}\n"
	     ".user line{stroke:#1565c0;stroke-width:1;stroke-dasharray:3 2}.user rect{fill:#1565c0}\n"
	     ".title{font-size:15px;font-weight:bold;fill:#222}.subtitle{font-size:11px;fill:#444}\n"
	     ".heading{font-size:13px;font-weight:bold;fill:#222}.side-note{font-size:10px;fill:#666}\n"
	     ".key{font-size:11px;fill:#333}.note{font-size:10px;fill:#555}.label{font-size:9px;fill:#4527a0}\n"
	     "</style>\n";
	s += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
	text(s, margin, margin + 14, "title", in.title);
	text(s, margin, margin + 32, "subtitle", in.subtitle);
	static const char* const names[2] = {"Front", "Side"};
	static const char* const ends[2][2] = {{"right", "left"}, {"back", "front"}};
	for (int v = 0; v < 2; v++) {
		const View& view = *views[v];
		double width = (extent[v].u_max - extent[v].u_min) * scale;
		s += "<g class=\"view\" id=\"" + std::string(v == 0 ? "front" : "side") + "\">\n";
		text(s, view.left + width / 2, top - 26, "heading", names[v], "middle");
		text(s, view.left - 4, top - 10, "side-note", ends[v][0], "end");
		text(s, view.left + width + 4, top - 10, "side-note", ends[v][1]);
		silhouette_paths(s, view);
		overlay(s, in, view, v == 1);
		s += "</g>\n";
	}
	legend(s, in, x, top - 26);
	s += "</svg>\n";
	return pic;
}

} // namespace skelfit_svg
